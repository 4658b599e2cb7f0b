#include "GeometryEditor.h"

#include "AntennaPairs.h"
#include "ConfigChecks.h"
#include "ConfigDocument.h"

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QSignalBlocker>
#include <QTableWidget>
#include <QVBoxLayout>

#include <cmath>

namespace reloki {

namespace {

constexpr int kPositionDecimals = 2;
constexpr char kAxisNames[3] = {'x', 'y', 'z'};
const QString kKindName = QStringLiteral("array.kind");
const QString kSpacingName = QStringLiteral("array.spacing_factor");
const QColor kErrorText(170, 0, 0);
const QColor kWarningText(160, 90, 0);
const QColor kOkText(30, 110, 50);

double numberOf(const ParameterValue &value)
{
    if (const auto *d = std::get_if<double>(&value))
        return *d;
    if (const auto *i = std::get_if<std::int32_t>(&value))
        return *i;
    return std::get<bool>(value) ? 1.0 : 0.0;
}

bool isGeometryParameter(const QString &name)
{
    return name.startsWith(QLatin1String("array.")) || name == QLatin1String("radio.channel") ||
           name.startsWith(QLatin1String("pdoa.bias_"));
}

// Whether a spin box shows something other than `stored`: a box whose
// text was never touched must not turn 12.6437 mm into an edit to 12.64.
bool differsAsShown(const QDoubleSpinBox *box, double stored)
{
    return std::abs(box->value() - stored) > 0.5 * std::pow(10.0, -box->decimals());
}

QString colouredLine(const QString &text, const QColor &colour)
{
    return QStringLiteral("<span style='color:%1'>%2</span>").arg(colour.name(), text.toHtmlEscaped());
}

} // namespace

GeometryEditor::GeometryEditor(ConfigDocument &document, QWidget *parent)
    : QWidget(parent), m_document(document), m_kind(new QComboBox(this)), m_spacing(new QDoubleSpinBox(this)),
      m_channel(new QLabel(this)), m_makeCustom(new QPushButton(tr("Edit as custom positions"), this)),
      m_rank(new QLabel(this)), m_ambiguous(new QLabel(this)), m_issues(new QLabel(this)),
      m_pairs(new QTableWidget(int(kPairCount), PairColumnCount, this)), m_previewLayout(nullptr),
      m_previewPlaceholder(new QLabel(tr("3D preview not available"), this))
{
    setObjectName(QStringLiteral("geometryEditor"));
    m_kind->setObjectName(QStringLiteral("geometryKind"));
    m_spacing->setObjectName(QStringLiteral("geometrySpacing"));
    m_channel->setObjectName(QStringLiteral("geometryChannel"));
    m_makeCustom->setObjectName(QStringLiteral("geometryMakeCustom"));
    m_rank->setObjectName(QStringLiteral("geometryRank"));
    m_ambiguous->setObjectName(QStringLiteral("geometryAmbiguous"));
    m_issues->setObjectName(QStringLiteral("geometryIssues"));
    m_pairs->setObjectName(QStringLiteral("geometryPairs"));

    const ParameterSchema &schema = m_document.schema();
    const ParameterSpec &kind = *schema.find(kKindName.toStdString());
    for (const std::string &name : kind.enumValues)
        m_kind->addItem(QString::fromStdString(name));
    m_kind->setToolTip(QString::fromStdString(kind.description));
    const ParameterSpec &spacing = *schema.find(kSpacingName.toStdString());
    m_spacing->setRange(spacing.minimum, spacing.maximum);
    m_spacing->setSingleStep(spacing.step);
    m_spacing->setDecimals(3);
    m_spacing->setToolTip(QString::fromStdString(spacing.description));
    m_makeCustom->setToolTip(tr("Switch array.kind to custom, starting from the positions shown"));

    auto *arrayBox = new QGroupBox(tr("Array"), this);
    auto *form = new QFormLayout;
    form->addRow(tr("Kind"), m_kind);
    form->addRow(tr("Spacing factor"), m_spacing);
    form->addRow(tr("Carrier"), m_channel);
    auto *grid = new QGridLayout;
    for (int axis = 0; axis < 3; ++axis)
        grid->addWidget(new QLabel(tr("%1 (mm)").arg(QLatin1Char(kAxisNames[axis])), this), 0, axis + 1,
                        Qt::AlignCenter);
    for (int antenna = 0; antenna < int(kAntennaCount); ++antenna) {
        grid->addWidget(new QLabel(tr("A%1").arg(antenna + 1), this), antenna + 1, 0);
        for (int axis = 0; axis < 3; ++axis) {
            const ParameterSpec &spec =
                *schema.find(antennaPositionParameterName(std::size_t(antenna), std::size_t(axis)));
            auto *box = new QDoubleSpinBox(this);
            box->setObjectName(QStringLiteral("geometryA%1_%2").arg(antenna + 1).arg(QLatin1Char(kAxisNames[axis])));
            box->setRange(spec.minimum, spec.maximum);
            box->setSingleStep(spec.step);
            box->setDecimals(kPositionDecimals);
            box->setKeyboardTracking(false);
            box->setToolTip(QString::fromStdString(spec.name));
            m_positions[std::size_t(antenna) * 3 + std::size_t(axis)] = box;
            grid->addWidget(box, antenna + 1, axis + 1);
            connect(box, &QDoubleSpinBox::editingFinished, this,
                    [this, antenna, axis] { commitPosition(antenna, axis); });
        }
    }
    auto *arrayLayout = new QVBoxLayout(arrayBox);
    arrayLayout->addLayout(form);
    arrayLayout->addLayout(grid);
    arrayLayout->addWidget(m_makeCustom);
    arrayLayout->addStretch(1);

    setUpPairsTable();

    for (QLabel *label : {m_rank, m_ambiguous, m_issues}) {
        label->setWordWrap(true);
        label->setTextFormat(Qt::RichText);
    }
    auto *checksBox = new QGroupBox(tr("Checks"), this);
    auto *checksLayout = new QVBoxLayout(checksBox);
    checksLayout->addWidget(m_rank);
    checksLayout->addWidget(m_ambiguous);
    checksLayout->addWidget(m_issues);
    checksLayout->addStretch(1);

    auto *pairsBox = new QGroupBox(tr("Pairs and biases"), this);
    auto *pairsLayout = new QVBoxLayout(pairsBox);
    pairsLayout->addWidget(m_pairs);

    auto *previewBox = new QGroupBox(tr("Preview"), this);
    previewBox->setObjectName(QStringLiteral("geometryPreviewArea"));
    m_previewLayout = new QVBoxLayout(previewBox);
    m_previewLayout->setContentsMargins(2, 2, 2, 2);
    m_previewPlaceholder->setAlignment(Qt::AlignCenter);
    m_previewPlaceholder->setWordWrap(true);
    m_previewLayout->addWidget(m_previewPlaceholder);

    auto *middle = new QVBoxLayout;
    middle->addWidget(pairsBox, 1);
    middle->addWidget(checksBox, 1);
    auto *layout = new QHBoxLayout(this);
    layout->setContentsMargins(2, 2, 2, 2);
    layout->addWidget(arrayBox, 0);
    layout->addLayout(middle, 1);
    layout->addWidget(previewBox, 1);

    connect(m_kind, &QComboBox::activated, this, [this](int index) {
        if (!m_refreshing)
            m_document.setValue(kKindName.toStdString(), ParameterValue{std::int32_t(index)});
    });
    connect(m_spacing, &QDoubleSpinBox::editingFinished, this, [this] {
        const std::string name = kSpacingName.toStdString();
        if (!m_refreshing && differsAsShown(m_spacing, numberOf(m_document.value(name))))
            m_document.setValue(name, ParameterValue{m_spacing->value()});
    });
    connect(m_makeCustom, &QPushButton::clicked, this, &GeometryEditor::makeCustom);
    connect(&m_document, &ConfigDocument::parameterChanged, this, [this](const QString &name) {
        if (isGeometryParameter(name))
            refresh();
    });
    connect(&m_document, &ConfigDocument::valuesReset, this, &GeometryEditor::refresh);
    refresh();
}

void GeometryEditor::setUpPairsTable()
{
    // One row a pair: its label, baseline and ambiguity shown, its bias edited.
    m_pairs->setHorizontalHeaderLabels({tr("Pair"), tr("Baseline (mm)"), tr("Ambiguous"), tr("Bias (deg)")});
    m_pairs->verticalHeader()->hide();
    m_pairs->horizontalHeader()->setStretchLastSection(true);
    m_pairs->verticalHeader()->setDefaultSectionSize(m_pairs->fontMetrics().height() + 6);
    for (int row = 0; row < int(kPairCount); ++row) {
        for (int column = 0; column < PairColumnCount; ++column) {
            auto *item = new QTableWidgetItem;
            item->setFlags(column == BiasColumn ? Qt::ItemIsEnabled | Qt::ItemIsSelectable | Qt::ItemIsEditable
                                                : Qt::ItemIsEnabled);
            item->setTextAlignment(column == PairLabelColumn ? Qt::AlignLeft | Qt::AlignVCenter
                                                             : Qt::AlignRight | Qt::AlignVCenter);
            m_pairs->setItem(row, column, item);
        }
        m_pairs->item(row, PairLabelColumn)->setText(QString::fromStdString(pairLabel(std::size_t(row))));
        m_pairs->item(row, BiasColumn)->setToolTip(QString::fromStdString(biasParameterName(std::size_t(row))));
    }
    m_pairs->resizeColumnsToContents();
    connect(m_pairs, &QTableWidget::itemChanged, this, [this](QTableWidgetItem *item) {
        if (!m_refreshing && item->column() == BiasColumn)
            commitBias(item->row());
    });
}

void GeometryEditor::setPreviewWidget(QWidget *preview)
{
    if (m_preview)
        m_preview->deleteLater();
    m_preview = preview;
    m_previewPlaceholder->setVisible(preview == nullptr);
    if (!preview)
        return;
    preview->setParent(m_previewLayout->parentWidget());
    preview->setMinimumSize(160, 140);
    m_previewLayout->addWidget(preview, 1);
    m_previewed.reset();
    refresh();
}

QString GeometryEditor::rankText() const { return m_rank->text(); }

QString GeometryEditor::ambiguousText() const { return m_ambiguous->text(); }

QString GeometryEditor::issuesText() const { return m_issues->text(); }

void GeometryEditor::refresh()
{
    m_refreshing = true;
    const ParameterSchema &schema = m_document.schema();
    const ParameterValues values = m_document.values();
    const ParameterSpec &kindSpec = *schema.find(kKindName.toStdString());
    const auto kindIndex = std::get_if<std::int32_t>(&values.at(kindSpec.name));
    const bool custom = kindIndex && *kindIndex == 2;
    {
        const QSignalBlocker blockKind(m_kind);
        m_kind->setCurrentIndex(kindIndex ? *kindIndex : -1);
        const QSignalBlocker blockSpacing(m_spacing);
        m_spacing->setValue(numberOf(values.at(kSpacingName.toStdString())));
    }
    m_spacing->setEnabled(!custom);
    m_makeCustom->setVisible(!custom);

    const Result<EstimationSettings> settings = estimationSettingsFromParameters(values);
    m_array = settings ? std::optional<ArrayGeometry>(settings->geometry) : std::nullopt;
    if (settings) {
        const Carrier &carrier = settings->geometry.carrier();
        m_channel->setText(tr("%1 MHz, \u03bb/2 = %2 mm")
                               .arg(carrier.frequencyHz / 1e6, 0, 'f', 1)
                               .arg(carrier.wavelength() * 500.0, 0, 'f', 2));
    } else {
        m_channel->setText(parameterDisplayText(*schema.find("radio.channel"), values.at("radio.channel")));
    }

    // The positions the array is computed from: the parameters for a custom
    // array, the derived ones for rta and orthogonal.
    ArrayGeometry::Positions shownMm{};
    for (std::size_t antenna = 0; antenna < kAntennaCount; ++antenna) {
        for (std::size_t axis = 0; axis < 3; ++axis) {
            const double parameterMm = numberOf(values.at(antennaPositionParameterName(antenna, axis)));
            const double mm =
                !custom && m_array ? m_array->positions()[antenna](Eigen::Index(axis)) * 1000.0 : parameterMm;
            shownMm[antenna](Eigen::Index(axis)) = mm;
            QDoubleSpinBox *box = m_positions[antenna * 3 + axis];
            const QSignalBlocker block(box);
            box->setValue(mm);
            box->setEnabled(custom);
        }
    }

    for (std::size_t pair = 0; pair < kPairCount; ++pair) {
        const int row = int(pair);
        const double lengthMm = (shownMm[kAntennaPairs[pair].n] - shownMm[kAntennaPairs[pair].o]).norm();
        m_pairs->item(row, BaselineColumn)->setText(QString::number(lengthMm, 'f', 2));
        QTableWidgetItem *ambiguous = m_pairs->item(row, AmbiguousColumn);
        ambiguous->setText(!m_array ? QStringLiteral("\u2014") : m_array->isAmbiguous(pair) ? tr("yes") : tr("no"));
        ambiguous->setForeground(m_array && m_array->isAmbiguous(pair) ? kWarningText : QColor(Qt::black));
        const ParameterSpec &bias = *schema.find(biasParameterName(pair));
        QTableWidgetItem *biasItem = m_pairs->item(row, BiasColumn);
        biasItem->setText(parameterEditText(bias, values.at(bias.name)));
        const ParameterSyncState state = m_document.state(bias.name);
        biasItem->setBackground(state == ParameterSyncState::Synced ? QBrush() : QBrush(QColor(255, 243, 196)));
    }

    // The checks of model/ConfigChecks that concern the array.
    const ConfigCheckResult checks = checkConfig(values);
    QStringList errors;
    QStringList warnings;
    for (const ConfigIssue &issue : checks.errors) {
        if (issue.involves(kindSpec.name) || issue.involves("array.a1_x_mm"))
            errors.append(QString::fromStdString(issue.message));
    }
    for (const ConfigIssue &issue : checks.warnings) {
        if (issue.involves(kindSpec.name) || issue.involves("array.a1_x_mm"))
            warnings.append(QString::fromStdString(issue.message));
    }
    if (!errors.isEmpty())
        m_rank->setText(colouredLine(tr("\u2717 %1").arg(errors.join(QStringLiteral("; "))), kErrorText));
    else if (m_array)
        m_rank->setText(
            colouredLine(tr("\u2713 Rank %1: the baselines span 3D").arg(numericalRank(m_array->rows())), kOkText));
    else
        m_rank->setText(colouredLine(tr("\u2717 %1").arg(QString::fromStdString(settings.error())), kErrorText));

    QStringList ambiguousPairs;
    if (m_array) {
        for (std::size_t pair = 0; pair < kPairCount; ++pair) {
            if (m_array->isAmbiguous(pair))
                ambiguousPairs.append(QString::fromStdString(pairLabel(pair)));
        }
        const QString halfWave = QString::number(m_array->carrier().wavelength() * 500.0, 'f', 2);
        m_ambiguous->setText(
            ambiguousPairs.isEmpty()
                ? colouredLine(tr("No ambiguous pair: every baseline is within \u03bb/2 = %1 mm").arg(halfWave),
                               kOkText)
                : colouredLine(tr("Ambiguous pairs (longer than \u03bb/2 = %1 mm, never used): %2")
                                   .arg(halfWave, ambiguousPairs.join(QStringLiteral(", "))),
                               kWarningText));
    } else {
        m_ambiguous->setText(colouredLine(tr("Ambiguous pairs: no array to judge"), kWarningText));
    }
    QStringList lines;
    for (const QString &warning : warnings)
        lines.append(colouredLine(QStringLiteral("\u26a0 ") + warning, kWarningText));
    for (std::size_t pair = 0; pair < kPairCount; ++pair) {
        const QString refused = m_document.validationMessage(biasParameterName(pair));
        if (!refused.isEmpty())
            lines.append(colouredLine(QStringLiteral("\u2717 ") + refused, kErrorText));
    }
    m_issues->setText(lines.join(QStringLiteral("<br>")));
    m_refreshing = false;

    if (m_array) {
        const Previewed key{m_array->positions(), m_array->carrier().frequencyHz, m_array->kind()};
        if (m_previewed != key) {
            m_previewed = key;
            emit previewArrayChanged(*m_array);
        }
    }
}

void GeometryEditor::commitPosition(int antenna, int axis)
{
    if (m_refreshing)
        return;
    const std::string name = antennaPositionParameterName(std::size_t(antenna), std::size_t(axis));
    QDoubleSpinBox *box = positionBox(antenna, axis);
    if (box->isEnabled() && differsAsShown(box, numberOf(m_document.value(name))))
        m_document.setValue(name, ParameterValue{box->value()});
}

void GeometryEditor::commitBias(int row)
{
    const std::string name = biasParameterName(std::size_t(row));
    if (!m_document.setValueText(name, m_pairs->item(row, BiasColumn)->text()))
        refresh(); // back to the value in force; the checks say why
}

void GeometryEditor::makeCustom()
{
    if (!m_array)
        return;
    std::vector<std::pair<std::string, ParameterValue>> values{
        {kKindName.toStdString(), ParameterValue{std::int32_t(2)}}};
    for (std::size_t antenna = 0; antenna < kAntennaCount; ++antenna) {
        for (std::size_t axis = 0; axis < 3; ++axis)
            values.emplace_back(antennaPositionParameterName(antenna, axis),
                                ParameterValue{m_array->positions()[antenna](Eigen::Index(axis)) * 1000.0});
    }
    m_document.setValues(values, tr("Edit the array as custom positions"));
}

} // namespace reloki
