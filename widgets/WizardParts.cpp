#include "WizardParts.h"

#include "BoardNames.h"

#include <QComboBox>
#include <QLabel>
#include <QSignalBlocker>
#include <QStringList>

namespace reloki {

namespace {

QString boardText(const BoardView &board)
{
    if (board.info && !board.info->usbSerial.empty())
        return QWizardPage::tr("%1 (USB serial %2)")
            .arg(boardTitle(board), QString::fromStdString(board.info->usbSerial));
    return boardTitle(board);
}

} // namespace

bool refreshWizardBoards(QComboBox &picker, const StationSnapshot &snapshot, QString &listed)
{
    QStringList keyParts;
    for (const BoardView &board : snapshot.boards)
        keyParts.append(boardText(board) + boardStateName(board.state));
    const QString key = keyParts.join(QLatin1Char('|'));
    if (key == listed)
        return false;
    listed = key;
    const QVariant current = picker.currentData();
    const QSignalBlocker blocker(&picker);
    picker.clear();
    for (const BoardView &board : snapshot.boards) {
        if (board.state == BoardState::Connected || board.state == BoardState::Stale)
            picker.addItem(boardText(board), board.slot);
    }
    const int index = picker.findData(current);
    picker.setCurrentIndex(index >= 0 ? index : 0);
    return true;
}

std::optional<int> wizardBoardSlot(const QComboBox &picker)
{
    const QVariant slot = picker.currentData();
    if (!slot.isValid())
        return std::nullopt;
    return slot.toInt();
}

void selectWizardBoard(QComboBox &picker, int slot)
{
    const int index = picker.findData(slot);
    if (index >= 0)
        picker.setCurrentIndex(index);
}

QLabel *wizardLabel(const QString &objectName, QWidget *parent, bool wrap)
{
    auto *label = new QLabel(parent);
    label->setObjectName(objectName);
    label->setWordWrap(wrap);
    return label;
}

} // namespace reloki
