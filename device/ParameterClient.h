#pragma once

#include "BoardSession.h"
#include "Messages.h"

#include <QObject>
#include <QString>
#include <QTimer>

#include <deque>
#include <map>
#include <optional>
#include <set>
#include <string>

namespace reloki {

struct ParameterClientOptions {
    int timeoutMs = 1000; ///< per attempt
    int retries = 2;      ///< attempts after the first
};

/// Reads and writes a board's parameters over a BoardSession: read all with
/// progress, set with read-back verification, save, reset, reboot; each
/// with a timeout and retries. One request is in flight at a time; the rest
/// wait in order. Outcomes are signals carrying the board's reason.
class ParameterClient : public QObject {
    Q_OBJECT
public:
    explicit ParameterClient(BoardSession &session, ParameterClientOptions options = {}, QObject *parent = nullptr);

    void readAll();
    /// Writes `value`, then reads it back; setFinished() says verified or why not.
    void set(const std::string &name, const proto::ParamWireValue &value);
    void save();
    void resetToDefaults();
    void reboot();

    /// The last value the board reported for each parameter.
    const std::map<std::string, proto::ParamWireValue> &values() const { return m_values; }
    bool busy() const { return m_current.has_value() || !m_queue.empty(); }

signals:
    void readProgress(int received, int total);
    void readAllFinished(bool ok, const QString &error);
    /// ok: the board acknowledged and a read-back returned the value written.
    void setFinished(const QString &name, bool ok, const QString &reason);
    /// save, reset or reboot: `request` is its message type name.
    void commandFinished(const QString &request, bool ok, const QString &reason);

private:
    enum class Kind { ReadAll, Set, Verify, Command };
    struct Operation {
        Kind kind = Kind::Command;
        std::string name;
        proto::ParamWireValue value;
        proto::Message request;
        int attempt = 0;
        std::optional<std::uint16_t> seq;
        std::size_t receivedBeforeRequest = 0; ///< read all: parameters held when the last request went out
        int requests = 0;                      ///< sent so far, retries included
    };

    void enqueue(Operation operation);
    void startNext();
    void sendCurrent();
    void onTimeout();
    void onFrame(const BoardFrame &frame);
    void onParamValue(const proto::ParamValue &value);
    void onAck(const proto::Ack &ack);
    void finishCurrent(bool ok, const QString &reason);

    BoardSession &m_session;
    ParameterClientOptions m_options;
    QTimer m_timer;
    std::deque<Operation> m_queue;
    std::optional<Operation> m_current;
    std::map<std::string, proto::ParamWireValue> m_values;
    std::set<std::uint16_t> m_readIndexes;
    int m_readTotal = -1;
};

/// True when a value read back is the one that was written (reals within
/// the precision of a 32-bit float, which boards may store).
bool sameParameterValue(const proto::ParamWireValue &written, const proto::ParamWireValue &readBack);
/// "165", "0.5", "true".
QString parameterValueText(const proto::ParamWireValue &value);

} // namespace reloki
