#pragma once

#include <QWidget>

namespace reloki {

/// The 3D view of the receiving board's frame (placeholder until the VTK
/// view lands).
class SceneView : public QWidget {
    Q_OBJECT
public:
    explicit SceneView(QWidget *parent = nullptr);
};

} // namespace reloki
