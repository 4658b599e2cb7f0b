#pragma once

#include <QWidget>

namespace reloki {

/// Placeholder: the six pairs of the board's array.
class ArrayPairsTable : public QWidget {
    Q_OBJECT
public:
    explicit ArrayPairsTable(QWidget *parent = nullptr);
};

} // namespace reloki
