#include "BoardSources.h"

#include "SerialLink.h"

namespace reloki::cli {

std::vector<std::unique_ptr<Link>> boardLinks(const BoardSources &sources)
{
    std::vector<std::unique_ptr<Link>> links;
    if (sources.simulation) {
        sim::SimLinkSettings board = *sources.simulation;
        for (const std::uint16_t id : board.scenario.stationBoards()) {
            board.boardId = id;
            links.push_back(std::make_unique<sim::SimLink>(board));
        }
        return links;
    }
    for (const QString &port : sources.ports) {
        SerialLinkSettings link;
        link.portName = port;
        links.push_back(std::make_unique<SerialLink>(link));
    }
    return links;
}

} // namespace reloki::cli
