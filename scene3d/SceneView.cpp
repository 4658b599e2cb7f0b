#include "SceneView.h"

namespace reloki {

SceneView::SceneView(QWidget *parent) : QWidget(parent) {}

} // namespace reloki
