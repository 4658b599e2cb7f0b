#include "EstimationService.h"

#include "Pipeline.h"
#include "PipelineHost.h"

#include <utility>

namespace reloki {

EstimationService::EstimationService(PipelineHost &host, QObject *parent) : QObject(parent), m_host(host) {}

void EstimationService::setStationMethod(StationMethod method)
{
    m_host.inPipeline([method](Pipeline &pipeline) { pipeline.setStationMethod(method); });
}

void EstimationService::addCorrection(std::shared_ptr<const CorrectionTable> table)
{
    m_host.inPipeline([table = std::move(table)](Pipeline &pipeline) { pipeline.addCorrection(table); });
}

void EstimationService::clearCorrections()
{
    m_host.inPipeline([](Pipeline &pipeline) { pipeline.clearCorrections(); });
}

void EstimationService::setWhatIf(int slot, const std::optional<EstimationSettings> &settings, quint64 generation)
{
    m_host.inPipeline(
        [slot, settings, generation](Pipeline &pipeline) { pipeline.setWhatIf(slot, settings, generation); });
}

void EstimationService::setSwarm(const std::optional<SwarmFeedSettings> &settings)
{
    m_host.inPipeline([settings](Pipeline &pipeline) { pipeline.setSwarm(settings); });
}

} // namespace reloki
