#include "ParameterService.h"

#include "ParameterClient.h"
#include "Pipeline.h"
#include "PipelineHost.h"
#include "StationState.h"

#include <utility>

namespace reloki {

namespace {

QString commandName(ParameterRequest request)
{
    return request == ParameterRequest::Save ? QStringLiteral("param_save") : QStringLiteral("reboot");
}

} // namespace

QString noBoardIn(const StationState &state, int slot)
{
    // Users know a board by its id, never by the slot the station keeps it in.
    const StationSnapshot snapshot = state.snapshot(0, 0);
    const BoardView *board = snapshot.board(slot);
    if (!board)
        return ParameterService::tr("no such board is connected");
    if (board->info)
        return ParameterService::tr("board %1 is not connected").arg(board->info->boardId);
    return ParameterService::tr("the board on %1 is not connected").arg(board->link);
}

// ---- ParameterModel (GUI thread) ------------------------------------------

ParameterModel::ParameterModel(ParameterService &service, int slot, QObject *parent)
    : QObject(parent), m_service(service), m_slot(slot)
{}

std::vector<ParameterRequestId> ParameterModel::pending() const
{
    std::vector<ParameterRequestId> ids;
    for (const auto &[id, waiting] : m_pending)
        ids.push_back(id);
    return ids;
}

ParameterRequestId ParameterModel::readAll(QObject *requester, ReplyHandler onReply, ProgressHandler onProgress)
{
    return request(ParameterRequest::ReadAll, {}, {}, requester, std::move(onReply), std::move(onProgress));
}

ParameterRequestId ParameterModel::write(const std::string &name, const ParameterValue &value, QObject *requester,
                                         ReplyHandler onReply)
{
    return request(ParameterRequest::Write, name, value, requester, std::move(onReply), {});
}

ParameterRequestId ParameterModel::save(QObject *requester, ReplyHandler onReply)
{
    return request(ParameterRequest::Save, {}, {}, requester, std::move(onReply), {});
}

ParameterRequestId ParameterModel::reboot(QObject *requester, ReplyHandler onReply)
{
    return request(ParameterRequest::Reboot, {}, {}, requester, std::move(onReply), {});
}

ParameterRequestId ParameterModel::request(ParameterRequest request, const std::string &name,
                                           const ParameterValue &value, QObject *requester, ReplyHandler onReply,
                                           ProgressHandler onProgress)
{
    const ParameterRequestId id = m_service.m_nextId++;
    m_pending[id] = Pending{requester, std::move(onReply), std::move(onProgress)};
    m_service.send(m_slot, id, request, name, value);
    return id;
}

void ParameterModel::onProgress(ParameterRequestId id, int received, int total)
{
    const auto found = m_pending.find(id);
    if (found != m_pending.end() && found->second.requester && found->second.onProgress)
        found->second.onProgress(received, total);
}

void ParameterModel::onReply(const ParameterReply &reply)
{
    const auto found = m_pending.find(reply.id);
    if (found == m_pending.end())
        return;
    const Pending waiting = std::move(found->second);
    m_pending.erase(found);
    const ParameterValues changed = take(reply.values);
    // The requester first, then every observer: a requester that observes
    // too sees its own answer before the change it brought.
    if (waiting.requester && waiting.onReply)
        waiting.onReply(reply);
    announce(changed);
}

ParameterValues ParameterModel::take(const ParameterValues &reported)
{
    ParameterValues changed;
    for (const auto &[name, value] : reported) {
        const auto known = m_values.find(name);
        if (known == m_values.end() || known->second != value)
            changed[name] = value;
    }
    for (const auto &[name, value] : changed)
        m_values[name] = value;
    return changed;
}

void ParameterModel::announce(const ParameterValues &changed)
{
    if (changed.empty())
        return;
    emit valuesChanged(changed);
    emit m_service.valuesChanged(m_slot, changed);
}

// ---- ParameterService -----------------------------------------------------

ParameterService::ParameterService(PipelineHost &host, QObject *parent) : QObject(parent), m_host(host) {}

ParameterModel &ParameterService::board(int slot)
{
    ParameterModel *&model = m_models[slot];
    if (!model)
        model = new ParameterModel(*this, slot, this);
    return *model;
}

ParameterReply ParameterService::failure(int slot, ParameterRequestId id, ParameterRequest request,
                                         const std::string &name) const
{
    ParameterReply reply;
    reply.id = id;
    reply.request = request;
    reply.name = name;
    reply.reason = noBoardIn(m_host.state(), slot);
    if (request == ParameterRequest::Save || request == ParameterRequest::Reboot)
        reply.command = commandName(request);
    return reply;
}

void ParameterService::send(int slot, ParameterRequestId id, ParameterRequest request, const std::string &name,
                            const ParameterValue &value)
{
    const bool queued = m_host.inPipeline([this, slot, id, request, name, value](Pipeline &pipeline) {
        Client *entry = client(pipeline, slot);
        if (!entry) {
            PipelineHost::toGui(
                this, [this, slot, reply = failure(slot, id, request, name)] { this->board(slot).onReply(reply); });
            return;
        }
        entry->waiting.push_back(Client::Waiting{id, request, name, {}});
        start(*entry, entry->waiting.back(), value);
    });
    if (!queued) {
        // Shut down: answered all the same, after the requester has its id.
        QMetaObject::invokeMethod(
            this, [this, slot, reply = failure(slot, id, request, name)] { board(slot).onReply(reply); },
            Qt::QueuedConnection);
    }
}

bool ParameterService::readInPipeline(Pipeline &pipeline, int slot, std::function<void(const ParameterReply &)> done)
{
    Client *entry = client(pipeline, slot);
    if (!entry)
        return false;
    entry->waiting.push_back(Client::Waiting{m_nextPipelineId++, ParameterRequest::ReadAll, {}, std::move(done)});
    start(*entry, entry->waiting.back(), {});
    return true;
}

void ParameterService::start(Client &entry, const Client::Waiting &waiting, const ParameterValue &value)
{
    switch (waiting.request) {
    case ParameterRequest::ReadAll:
        entry.client->readAll();
        break;
    case ParameterRequest::Write:
        entry.client->set(waiting.name, value);
        break;
    case ParameterRequest::Save:
        entry.client->save();
        break;
    case ParameterRequest::Reboot:
        entry.client->reboot();
        break;
    }
}

ParameterService::Client *ParameterService::client(Pipeline &pipeline, int slot)
{
    if (slot < 0 || slot >= pipeline.boardCount())
        return nullptr;
    Client &entry = m_clients[slot];
    if (entry.client)
        return &entry;
    // The pipeline's child: it dies with it, in its thread.
    auto *client = new ParameterClient(pipeline.session(slot), {}, &pipeline);
    entry.client = client;
    // One request at a time, answered in order: the oldest waiting one is
    // the one in flight.
    connect(client, &ParameterClient::readProgress, client, [this, slot](int received, int total) {
        const Client &owner = m_clients[slot];
        if (owner.waiting.empty() || owner.waiting.front().inPipeline)
            return;
        const ParameterRequestId id = owner.waiting.front().id;
        PipelineHost::toGui(this, [this, slot, id, received, total] { board(slot).onProgress(id, received, total); });
    });
    connect(client, &ParameterClient::readAllFinished, client,
            [this, slot](bool ok, const QString &error) { finish(slot, m_clients[slot], ok, error); });
    connect(
        client, &ParameterClient::setFinished, client,
        [this, slot](const QString &, bool ok, const QString &reason) { finish(slot, m_clients[slot], ok, reason); });
    connect(client, &ParameterClient::commandFinished, client,
            [this, slot](const QString &request, bool ok, const QString &reason) {
                finish(slot, m_clients[slot], ok, reason, request);
            });
    return &entry;
}

void ParameterService::finish(int slot, Client &entry, bool ok, const QString &reason, const QString &command)
{
    if (entry.waiting.empty())
        return;
    Client::Waiting answered = std::move(entry.waiting.front());
    entry.waiting.pop_front();
    ParameterReply reply;
    reply.id = answered.id;
    reply.request = answered.request;
    reply.name = answered.name;
    reply.ok = ok;
    reply.reason = reason;
    reply.command = command;
    // The client's values are read here, in its thread; only copies go on.
    for (const auto &[name, value] : entry.client->values())
        reply.values[name] = value;
    if (answered.request == ParameterRequest::Write) {
        if (const auto found = reply.values.find(answered.name); found != reply.values.end())
            reply.boardValue = found->second;
    }
    if (answered.inPipeline) {
        answered.inPipeline(reply);
        // The model holds what the board reported, whoever asked.
        PipelineHost::toGui(this, [this, slot, values = reply.values] {
            ParameterModel &model = board(slot);
            model.announce(model.take(values));
        });
        return;
    }
    PipelineHost::toGui(this, [this, slot, reply] { board(slot).onReply(reply); });
}

} // namespace reloki
