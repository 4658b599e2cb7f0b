#pragma once

#include "EstimationSettings.h"
#include "ParameterSchema.h"

#include <QObject>
#include <QPointer>
#include <QString>

#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace reloki {

class StationState;

class ParameterClient;
class ParameterService;
class Pipeline;
class PipelineHost;

/// Every request to a board's parameters has one, unique in the station.
using ParameterRequestId = quint64;

enum class ParameterRequest { ReadAll, Write, Save, Reboot };

/// The answer to one request, delivered to whoever made it and nobody else.
struct ParameterReply {
    ParameterRequestId id = 0;
    ParameterRequest request = ParameterRequest::ReadAll;
    std::string name; ///< Write: the parameter
    QString command;  ///< Save, Reboot: its message type name ("param_save", "reboot")
    bool ok = false;  ///< Write: acknowledged and verified by read-back
    QString reason;   ///< why not, in the board's words where it gave them
    /// The last value the board reported for each parameter, after this.
    ParameterValues values;
    /// Write: what the board last reported for `name` (nullopt: nothing yet).
    std::optional<ParameterValue> boardValue;
};

/// One board's parameters as the station knows them (GUI thread): the
/// values the board last reported and the requests waiting for an answer.
/// Its requests run on the board's ParameterClient in the pipeline thread,
/// one at a time in order; each answer goes to the requester's handler
/// only, and valuesChanged() tells every observer what the board now holds
/// (whoever asked), so no view watches another's replies.
class ParameterModel : public QObject {
    Q_OBJECT
public:
    using ReplyHandler = std::function<void(const ParameterReply &)>;
    using ProgressHandler = std::function<void(int received, int total)>;

    int slot() const { return m_slot; }
    /// The last value the board reported for each parameter.
    const ParameterValues &values() const { return m_values; }
    /// Asked and not answered yet, oldest first.
    std::vector<ParameterRequestId> pending() const;
    bool isPending(ParameterRequestId id) const { return m_pending.contains(id); }

    /// Each request is answered once through `onReply`, in `requester`'s
    /// thread; nothing is delivered once `requester` is gone. A slot with
    /// no board answers with a failure.
    ParameterRequestId readAll(QObject *requester, ReplyHandler onReply, ProgressHandler onProgress = {});
    /// Writes and verifies by read-back.
    ParameterRequestId write(const std::string &name, const ParameterValue &value, QObject *requester,
                             ReplyHandler onReply);
    ParameterRequestId save(QObject *requester, ReplyHandler onReply);
    ParameterRequestId reboot(QObject *requester, ReplyHandler onReply);

signals:
    /// Parameters whose value the board reported differently from before
    /// (names and their new values), after the reply that brought them to
    /// its requester (another service's requests included).
    void valuesChanged(const reloki::ParameterValues &changed);

private:
    friend class ParameterService;
    struct Pending {
        QPointer<QObject> requester;
        ReplyHandler onReply;
        ProgressHandler onProgress;
    };
    ParameterModel(ParameterService &service, int slot, QObject *parent);
    ParameterRequestId request(ParameterRequest request, const std::string &name, const ParameterValue &value,
                               QObject *requester, ReplyHandler onReply, ProgressHandler onProgress);
    void onProgress(ParameterRequestId id, int received, int total);
    void onReply(const ParameterReply &reply);
    /// Takes what the board reported; the names whose value changed.
    ParameterValues take(const ParameterValues &reported);
    void announce(const ParameterValues &changed);

    ParameterService &m_service;
    int m_slot;
    ParameterValues m_values;
    std::map<ParameterRequestId, Pending> m_pending;
};

/// The station's parameter models, one per board slot, and their way into
/// the pipeline thread: each board's ParameterClient lives there, made on
/// first use, with the ids of its requests in the order it answers them.
class ParameterService : public QObject {
    Q_OBJECT
public:
    ParameterService(PipelineHost &host, QObject *parent = nullptr);

    /// The model of `slot`, made on first use (kept for the station's life).
    ParameterModel &board(int slot);

    /// Pipeline thread only: a read all of `slot` for another service (a
    /// calibration's "before"), in the same queue as the models' requests.
    /// `done` runs in the pipeline thread; false when there is no board.
    bool readInPipeline(Pipeline &pipeline, int slot, std::function<void(const ParameterReply &)> done);

signals:
    /// ParameterModel::valuesChanged of any board, with its slot.
    void valuesChanged(int slot, const reloki::ParameterValues &changed);

private:
    friend class ParameterModel;
    /// Pipeline-thread side of one board.
    struct Client {
        ParameterClient *client = nullptr;
        struct Waiting {
            ParameterRequestId id = 0;
            ParameterRequest request = ParameterRequest::ReadAll;
            std::string name;
            /// Set for a pipeline-thread request; else the answer goes to the model.
            std::function<void(const ParameterReply &)> inPipeline;
        };
        std::deque<Waiting> waiting; ///< in the order the client answers
    };
    /// Queues the request into the pipeline thread (GUI thread).
    void send(int slot, ParameterRequestId id, ParameterRequest request, const std::string &name,
              const ParameterValue &value);
    /// Pipeline thread: the slot's client, made and wired on first use.
    Client *client(Pipeline &pipeline, int slot);
    void start(Client &entry, const Client::Waiting &waiting, const ParameterValue &value);
    void finish(int slot, Client &entry, bool ok, const QString &reason, const QString &command = {});
    ParameterReply failure(int slot, ParameterRequestId id, ParameterRequest request, const std::string &name) const;

    PipelineHost &m_host;
    ParameterRequestId m_nextId = 1;                  ///< GUI thread
    std::map<int, ParameterModel *> m_models;         ///< GUI thread
    ParameterRequestId m_nextPipelineId = 1ULL << 62; ///< pipeline thread (never meets the GUI's ids)
    std::map<int, Client> m_clients;                  ///< pipeline thread
};

/// Why a request to the board in `slot` was refused, as every service says
/// it: "board 3 is not connected", "the board on /dev/ttyACM0 is not
/// connected" before it said its id, "no such board is connected".
QString noBoardIn(const StationState &state, int slot);

} // namespace reloki
