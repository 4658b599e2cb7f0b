#pragma once

#include "BoardEstimator.h"
#include "CorrectionTable.h"
#include "EstimationSettings.h"
#include "SwarmFeed.h"

#include <QObject>

#include <memory>
#include <optional>

namespace reloki {

class PipelineHost;

/// How the station estimates each RPP, chosen in the window and applied in
/// the pipeline thread: the Estimator selector, the correction tables
/// opened, the configuration editor's what-if preview, and the swarm frame.
class EstimationService : public QObject {
    Q_OBJECT
public:
    EstimationService(PipelineHost &host, QObject *parent = nullptr);

    /// The window's Estimator selector: every board, now and later.
    void setStationMethod(reloki::StationMethod method);
    /// A correction table opened: it corrects the boards it fits
    /// (Pipeline::addCorrection); clearCorrections ends every correction.
    void addCorrection(std::shared_ptr<const reloki::CorrectionTable> table);
    void clearCorrections();
    /// The what-if preview: `slot`'s later samples also carry their phases
    /// estimated with `settings`, tagged `generation` (nullopt ends it).
    void setWhatIf(int slot, const std::optional<reloki::EstimationSettings> &settings, quint64 generation);
    /// The swarm frame: every board's estimates placed in a reference
    /// board's frame in the pipeline thread, the poses in the snapshot's
    /// `swarm` (and recorded while recording); nullopt turns it off
    /// (Pipeline::setSwarm).
    void setSwarm(const std::optional<reloki::SwarmFeedSettings> &settings);

private:
    PipelineHost &m_host;
};

} // namespace reloki
