#pragma once

#include "ArrayGeometry.h"

#include <QWidget>

#include <array>
#include <optional>

class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QPushButton;
class QTableWidget;
class QVBoxLayout;

namespace reloki {

class ConfigDocument;

/// The array part of a ConfigDocument: array kind, spacing factor and the
/// four antenna positions (mm, editable for the custom kind; the derived
/// positions shown for rta and orthogonal), the rank check and the
/// ambiguous pairs of model/ConfigChecks, and the six pairs with their
/// baselines and biases (the bias column is editable). Every change is an
/// undoable edit of the document.
///
/// The 3D preview is given from outside (widgets/ has no VTK): the window
/// hands in a SceneView with setPreviewWidget() and draws each
/// previewArrayChanged() array in it.
class GeometryEditor : public QWidget {
    Q_OBJECT
public:
    enum PairColumn { PairLabelColumn, BaselineColumn, AmbiguousColumn, BiasColumn, PairColumnCount };

    /// objectNames: "geometryEditor", "geometryKind", "geometrySpacing",
    /// "geometryChannel", "geometryA<n>_<axis>" (A1_x .. A4_z),
    /// "geometryMakeCustom", "geometryRank", "geometryAmbiguous",
    /// "geometryIssues", "geometryPairs", "geometryPreviewArea".
    explicit GeometryEditor(ConfigDocument &document, QWidget *parent = nullptr);

    /// Puts `preview` (e.g. a small SceneView) in the preview area; the
    /// editor takes ownership. Emits previewArrayChanged() at once.
    void setPreviewWidget(QWidget *preview);
    QWidget *previewWidget() const { return m_preview; }

    QDoubleSpinBox *positionBox(int antenna, int axis) const
    {
        return m_positions[std::size_t(antenna) * 3 + std::size_t(axis)];
    }
    QTableWidget *pairsTable() const { return m_pairs; }
    QString rankText() const;
    QString ambiguousText() const;
    QString issuesText() const;
    /// The edited array, when the edited values make one.
    const std::optional<ArrayGeometry> &shownArray() const { return m_array; }

signals:
    /// The edited values make this array (after every relevant edit).
    void previewArrayChanged(const reloki::ArrayGeometry &array);

private:
    void setUpPairsTable();
    void refresh();
    void commitPosition(int antenna, int axis);
    void commitBias(int row);
    void makeCustom();

    ConfigDocument &m_document;
    QComboBox *m_kind;
    QDoubleSpinBox *m_spacing;
    QLabel *m_channel;
    std::array<QDoubleSpinBox *, 12> m_positions{};
    QPushButton *m_makeCustom;
    QLabel *m_rank;
    QLabel *m_ambiguous;
    QLabel *m_issues;
    QTableWidget *m_pairs;
    QVBoxLayout *m_previewLayout;
    QWidget *m_preview = nullptr;
    QLabel *m_previewPlaceholder;
    bool m_refreshing = false;
    std::optional<ArrayGeometry> m_array;
    /// What the preview was last given, so that unrelated edits do not redraw
    /// it: the positions, the carrier and the kind its caption names.
    struct Previewed {
        ArrayGeometry::Positions positions;
        double frequencyHz = 0.0;
        ArrayKind kind = ArrayKind::Rta;
        bool operator==(const Previewed &) const = default;
    };
    std::optional<Previewed> m_previewed;
};

} // namespace reloki
