#include "ParameterClient.h"

#include <cmath>

namespace reloki {

bool sameParameterValue(const proto::ParamWireValue &written, const proto::ParamWireValue &readBack)
{
    if (written.index() != readBack.index())
        return false;
    if (const auto *a = std::get_if<double>(&written)) {
        const double b = std::get<double>(readBack);
        return std::abs(*a - b) <= 1e-6 * std::max(1.0, std::abs(*a));
    }
    return written == readBack;
}

QString parameterValueText(const proto::ParamWireValue &value)
{
    if (const auto *i = std::get_if<std::int32_t>(&value))
        return QString::number(*i);
    if (const auto *d = std::get_if<double>(&value))
        return QString::number(*d, 'g', 17);
    return std::get<bool>(value) ? QStringLiteral("true") : QStringLiteral("false");
}

ParameterClient::ParameterClient(BoardSession &session, ParameterClientOptions options, QObject *parent)
    : QObject(parent), m_session(session), m_options(options)
{
    m_timer.setSingleShot(true);
    connect(&m_timer, &QTimer::timeout, this, &ParameterClient::onTimeout);
    connect(&m_session, &BoardSession::frameReceived, this, &ParameterClient::onFrame);
}

void ParameterClient::readAll()
{
    Operation op;
    op.kind = Kind::ReadAll;
    op.request = proto::ParamListRequest{};
    enqueue(std::move(op));
}

void ParameterClient::set(const std::string &name, const proto::ParamWireValue &value)
{
    Operation op;
    op.kind = Kind::Set;
    op.name = name;
    op.value = value;
    op.request = proto::ParamSet{name, value};
    enqueue(std::move(op));
}

void ParameterClient::save()
{
    Operation op;
    op.request = proto::ParamSave{};
    enqueue(std::move(op));
}

void ParameterClient::resetToDefaults()
{
    Operation op;
    op.request = proto::ParamReset{};
    enqueue(std::move(op));
}

void ParameterClient::reboot()
{
    Operation op;
    op.request = proto::Reboot{};
    enqueue(std::move(op));
}

void ParameterClient::enqueue(Operation operation)
{
    m_queue.push_back(std::move(operation));
    if (!m_current)
        startNext();
}

void ParameterClient::startNext()
{
    // A slot of a finished signal may already have started the next
    // request (enqueue); starting another would orphan it.
    if (m_current || m_queue.empty())
        return;
    m_current = std::move(m_queue.front());
    m_queue.pop_front();
    if (m_current->kind == Kind::ReadAll) {
        m_readIndexes.clear();
        m_readTotal = -1;
    }
    sendCurrent();
}

void ParameterClient::sendCurrent()
{
    m_current->receivedBeforeRequest = m_readIndexes.size();
    ++m_current->requests;
    m_current->seq = m_session.send(m_current->request);
    m_timer.start(m_options.timeoutMs);
}

void ParameterClient::onTimeout()
{
    if (!m_current)
        return;
    if (m_current->kind == Kind::ReadAll && m_readIndexes.size() > m_current->receivedBeforeRequest) {
        // The last request brought parameters the earlier ones lost: ask
        // again, and count as retries only requests that bring nothing new,
        // so a lossy link still completes the read.
        sendCurrent();
        return;
    }
    if (m_current->attempt < m_options.retries) {
        ++m_current->attempt;
        sendCurrent();
        return;
    }
    const int attempts = m_options.retries + 1;
    switch (m_current->kind) {
    case Kind::ReadAll:
        finishCurrent(false, m_readTotal < 0
                                 ? QStringLiteral("no parameters from the board after %1 requests").arg(attempts)
                                 : QStringLiteral("received %1 of %2 parameters after %3 requests")
                                       .arg(m_readIndexes.size())
                                       .arg(m_readTotal)
                                       .arg(m_current->requests));
        break;
    case Kind::Set:
        finishCurrent(false, QStringLiteral("no answer from the board after %1 attempts").arg(attempts));
        break;
    case Kind::Verify:
        finishCurrent(false,
                      QStringLiteral("written, but the read-back got no answer after %1 attempts").arg(attempts));
        break;
    case Kind::Command:
        finishCurrent(false, QStringLiteral("no answer from the board after %1 attempts").arg(attempts));
        break;
    }
}

void ParameterClient::onFrame(const BoardFrame &frame)
{
    if (const auto *value = std::get_if<proto::ParamValue>(&frame.frame.message))
        onParamValue(*value);
    else if (const auto *ack = std::get_if<proto::Ack>(&frame.frame.message))
        onAck(*ack);
}

void ParameterClient::onParamValue(const proto::ParamValue &value)
{
    m_values[value.name] = value.value;
    if (!m_current)
        return;
    if (m_current->kind == Kind::ReadAll) {
        m_readTotal = value.count;
        m_readIndexes.insert(value.index);
        emit readProgress(static_cast<int>(m_readIndexes.size()), m_readTotal);
        if (static_cast<int>(m_readIndexes.size()) >= m_readTotal)
            finishCurrent(true, {});
        else
            m_timer.start(m_options.timeoutMs); // still arriving
    } else if (m_current->kind == Kind::Verify && value.name == m_current->name) {
        if (sameParameterValue(m_current->value, value.value))
            finishCurrent(true, {});
        else
            finishCurrent(false, QStringLiteral("the board holds %1 after writing %2")
                                     .arg(parameterValueText(value.value), parameterValueText(m_current->value)));
    }
}

void ParameterClient::onAck(const proto::Ack &ack)
{
    if (!m_current || !m_current->seq || ack.requestSeq != *m_current->seq)
        return;
    if (ack.requestType != static_cast<std::uint8_t>(proto::messageType(m_current->request)))
        return;
    if (ack.code != proto::AckCode::Ok) {
        QString reason = QString::fromUtf8(proto::ackCodeName(ack.code).data());
        if (!ack.detail.empty())
            reason += QStringLiteral(": ") + QString::fromStdString(ack.detail);
        finishCurrent(false, reason);
        return;
    }
    if (m_current->kind == Kind::Set) {
        // Acknowledged: now read it back to be sure what the board holds.
        m_current->kind = Kind::Verify;
        m_current->attempt = 0;
        m_current->request = proto::ParamGet{m_current->name};
        sendCurrent();
        return;
    }
    if (m_current->kind == Kind::Command)
        finishCurrent(true, {});
}

void ParameterClient::finishCurrent(bool ok, const QString &reason)
{
    m_timer.stop();
    const Operation op = std::move(*m_current);
    m_current.reset();
    switch (op.kind) {
    case Kind::ReadAll:
        emit readAllFinished(ok, reason);
        break;
    case Kind::Set:
    case Kind::Verify:
        emit setFinished(QString::fromStdString(op.name), ok, reason);
        break;
    case Kind::Command:
        emit commandFinished(
            QString::fromUtf8(proto::messageTypeName(static_cast<std::uint8_t>(proto::messageType(op.request))).data()),
            ok, reason);
        break;
    }
    startNext();
}

} // namespace reloki
