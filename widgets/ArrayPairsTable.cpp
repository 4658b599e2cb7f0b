#include "ArrayPairsTable.h"

namespace reloki {

ArrayPairsTable::ArrayPairsTable(QWidget *parent) : QWidget(parent) {}

} // namespace reloki
