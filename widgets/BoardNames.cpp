#include "BoardNames.h"

#include <QCoreApplication>

namespace reloki {

namespace {

QString tr(const char *text) { return QCoreApplication::translate("BoardNames", text); }

} // namespace

QString boardName(const BoardView &board)
{
    return board.info ? tr("board %1").arg(board.info->boardId) : tr("board not yet identified on %1").arg(board.link);
}

QString boardTitle(const BoardView &board)
{
    const QString name = boardName(board);
    return name.left(1).toUpper() + name.mid(1);
}

QString boardShortName(const BoardView &board)
{
    return board.info ? tr("board %1").arg(board.info->boardId) : board.link;
}

QString boardName(const StationSnapshot &snapshot, int slot)
{
    for (const BoardView &board : snapshot.boards) {
        if (board.slot == slot)
            return boardName(board);
    }
    return tr("board not yet identified");
}

QString neighbourTitle(const NeighbourKey &key, const StationSnapshot &snapshot)
{
    return tr("Neighbour %1 \u00b7 %2").arg(key.neighbourId).arg(boardName(snapshot, key.slot));
}

QString typicalNeighbourTitle()
{
    constexpr std::uint16_t kTypicalId = 88;
    StationSnapshot snapshot;
    BoardView board;
    board.info = proto::BoardInfo{};
    board.info->boardId = kTypicalId;
    snapshot.boards.push_back(board);
    return neighbourTitle(NeighbourKey{board.slot, kTypicalId}, snapshot);
}

} // namespace reloki
