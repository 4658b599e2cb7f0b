#include "AwayText.h"

#include "TimeText.h"

#include <QCoreApplication>

namespace reloki {

const BoardView *boardAway(const StationSnapshot &snapshot, int slot)
{
    const BoardView *board = snapshot.board(slot);
    return board && !boardIsLive(board->state) ? board : nullptr;
}

QString awayText(const BoardView &board)
{
    const QString state = boardStateName(board.state);
    if (board.info)
        return QCoreApplication::translate("AwayText", "board %1 away (%2)").arg(board.info->boardId).arg(state);
    return QCoreApplication::translate("AwayText", "the board on %1 away (%2)").arg(board.link, state);
}

QString lastSeenText(qint64 lastSeenUs, qint64 nowUs)
{
    return QCoreApplication::translate("AwayText", "last seen %1 ago")
        .arg(durationText(double(nowUs - lastSeenUs) / 1e6));
}

} // namespace reloki
