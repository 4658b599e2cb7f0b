#include "ConfigDocument.h"

#include "ConfigEditCommand.h"
#include "ParameterClient.h"
#include "ParameterService.h"

namespace reloki {

namespace {

// The board's id is what the station knows it by: resetting every
// parameter must not turn board 3 into board 1.
constexpr std::string_view kNodeIdName = "board.node_id";

QString text(const std::string &s) { return QString::fromStdString(s); }

ParameterValues schemaDefaults()
{
    ParameterValues values;
    for (const ParameterSpec &spec : ParameterSchema::board().parameters())
        values[spec.name] = spec.defaultValue;
    return values;
}

/// The limits in the display unit, for a refusal whose message names them
/// in the stored unit (a range offset typed in cm, checked in m).
QString displayUnitLimits(const ParameterSpec &spec)
{
    if (spec.displayScale == 1.0 || (spec.type != ParameterType::Int && spec.type != ParameterType::Real))
        return {};
    return ConfigDocument::tr(" (in %1: %2 to %3)")
        .arg(text(spec.displayUnit), parameterDisplayText(spec, ParameterValue{spec.minimum}),
             parameterDisplayText(spec, ParameterValue{spec.maximum}));
}

} // namespace

QString parameterDisplayText(const ParameterSpec &spec, const ParameterValue &value)
{
    return text(ParameterSchema::formatValue(spec, value));
}

QString parameterCellText(const ParameterSpec &spec, const ParameterValue &value)
{
    const auto *real = std::get_if<double>(&value);
    if (!real || spec.type != ParameterType::Real || spec.displayScale != 1.0)
        return parameterDisplayText(spec, value);
    const QString number = QString::number(*real, 'g', 6);
    return spec.displayUnit.empty() ? number : number + QLatin1Char(' ') + text(spec.displayUnit);
}

QString parameterEditText(const ParameterSpec &spec, const ParameterValue &value)
{
    QString shown = parameterDisplayText(spec, value);
    const QString unitSuffix = QLatin1Char(' ') + text(spec.displayUnit);
    if (!spec.displayUnit.empty() && spec.type != ParameterType::Enum && shown.endsWith(unitSuffix))
        shown.chop(unitSuffix.size());
    return shown;
}

ConfigDocument::ConfigDocument(QObject *parent) : QObject(parent), m_baseline(schemaDefaults())
{
    m_undo.setObjectName(QStringLiteral("configUndoStack"));
}

// ---- the board edited ------------------------------------------------------

void ConfigDocument::setBoard(std::optional<int> slot, const ConfigBoardIdentity &identity)
{
    if (slot == m_slot) {
        setIdentity(identity);
        return;
    }
    m_slot = slot;
    m_identity = identity;
    m_connected = false;
    m_reading = false;
    m_flashDirty = false;
    m_writing.clear();
    m_fileWrite.reset();
    m_failures.clear();
    m_rebootAdvice.clear();
    if (!slot) {
        // Offline the board's last values stay what the edits sit on, so
        // what was shown is still shown.
        ParameterValues baseline = schemaDefaults();
        for (const auto &[name, value] : m_baseline)
            baseline[name] = value;
        m_baseline = std::move(baseline);
        m_haveBoardValues = false;
        dropEditsMatchingBaseline();
    } else {
        // A board's values are unknown until read; the edits wait on top.
        m_haveBoardValues = false;
        m_baseline.clear();
    }
    emit boardChanged();
    emit valuesReset();
    emitPendingCount();
}

void ConfigDocument::setIdentity(const ConfigBoardIdentity &identity)
{
    if (identity == m_identity)
        return;
    m_identity = identity;
    emit boardChanged();
}

void ConfigDocument::setConnected(bool connected)
{
    if (!m_slot || connected == m_connected)
        return;
    m_connected = connected;
    emit boardChanged();
}

// ---- values ----------------------------------------------------------------

ParameterValue ConfigDocument::value(std::string_view name) const
{
    if (const auto edit = m_edits.find(name); edit != m_edits.end())
        return edit->second;
    if (const auto base = m_baseline.find(name); base != m_baseline.end())
        return base->second;
    return parameterOrDefault({}, name).value_or(ParameterValue{0.0});
}

std::optional<ParameterValue> ConfigDocument::baselineValue(std::string_view name) const
{
    if (const auto base = m_baseline.find(name); base != m_baseline.end())
        return base->second;
    return std::nullopt;
}

ParameterValues ConfigDocument::values() const
{
    ParameterValues all = m_baseline;
    for (const ParameterSpec &spec : schema().parameters())
        all[spec.name] = value(spec.name);
    return all;
}

ParameterValues ConfigDocument::valuesWithEdits(const std::set<std::string, std::less<>> &names) const
{
    ParameterValues all = schemaDefaults();
    for (const auto &[name, value] : m_baseline)
        all[name] = value;
    for (const auto &[name, value] : m_edits) {
        if (names.contains(name))
            all[name] = value;
    }
    return all;
}

ParameterSyncState ConfigDocument::state(std::string_view name) const
{
    if (m_writing.contains(name))
        return ParameterSyncState::Writing;
    if (m_failures.contains(name))
        return ParameterSyncState::Failed;
    if (m_edits.contains(name))
        return ParameterSyncState::Pending;
    return ParameterSyncState::Synced;
}

QString ConfigDocument::failureReason(std::string_view name) const
{
    const auto found = m_failures.find(name);
    return found == m_failures.end() ? QString() : found->second;
}

QString ConfigDocument::validationMessage(std::string_view name) const
{
    const auto found = m_validation.find(name);
    return found == m_validation.end() ? QString() : found->second;
}

bool ConfigDocument::isModifiedFromDefault(std::string_view name) const
{
    const ParameterSpec *spec = schema().find(name);
    return spec && !sameParameterValue(spec->defaultValue, value(name));
}

QStringList ConfigDocument::pendingNames() const
{
    QStringList names;
    for (const ParameterSpec &spec : schema().parameters()) {
        if (m_edits.contains(spec.name))
            names.append(text(spec.name));
    }
    return names;
}

Result<EstimationSettings> ConfigDocument::editedSettings() const { return estimationSettingsFromParameters(values()); }

// ---- edits -----------------------------------------------------------------

bool ConfigDocument::setValueText(const std::string &name, const QString &typed)
{
    const ParameterSpec *spec = schema().find(name);
    if (!spec) {
        emit message(tr("unknown parameter '%1'").arg(text(name)));
        return false;
    }
    Result<ParameterValue> parsed = ParameterSchema::parseValue(*spec, typed.toStdString());
    if (!parsed) {
        m_validation[name] = text(parsed.error()) + displayUnitLimits(*spec);
        emit parameterChanged(text(name));
        return false;
    }
    return setValue(name, *parsed);
}

bool ConfigDocument::setValue(const std::string &name, const ParameterValue &value)
{
    return setValues({{name, value}}, {});
}

bool ConfigDocument::setValues(const std::vector<std::pair<std::string, ParameterValue>> &values,
                               const QString &description)
{
    // All or nothing: a half-applied set is worse than a refused one.
    bool refused = false;
    for (const auto &[name, value] : values) {
        if (const std::optional<ParameterError> error = schema().validate(name, value)) {
            const ParameterSpec *spec = schema().find(name);
            m_validation[name] = text(error->message) + (spec ? displayUnitLimits(*spec) : QString());
            emit parameterChanged(text(name));
            refused = true;
        }
    }
    if (refused)
        return false;

    std::vector<ConfigChange> changes;
    for (const auto &[name, value] : values) {
        const ParameterValue before = this->value(name);
        if (m_validation.erase(name) > 0)
            emit parameterChanged(text(name));
        if (before.index() == value.index() && sameParameterValue(before, value))
            continue;
        changes.push_back(ConfigChange{name, before, value});
    }
    if (changes.empty())
        return true;
    QString label = description;
    if (label.isEmpty()) {
        const ParameterSpec &spec = *schema().find(changes.front().name);
        label = changes.size() == 1
                    ? tr("Set %1 to %2").arg(text(spec.name), parameterDisplayText(spec, changes.front().after))
                    : tr("Set %n parameter(s)", nullptr, int(changes.size()));
    }
    m_undo.push(new ConfigEditCommand(*this, std::move(changes), label));
    return true;
}

void ConfigDocument::resetToDefault(const std::string &name)
{
    if (const ParameterSpec *spec = schema().find(name); spec && !spec->readOnly)
        setValues({{name, spec->defaultValue}}, tr("Reset %1 to its default").arg(text(name)));
}

void ConfigDocument::resetAllToDefaults()
{
    std::vector<std::pair<std::string, ParameterValue>> defaults;
    for (const ParameterSpec &spec : schema().parameters()) {
        if (!spec.readOnly && spec.name != kNodeIdName)
            defaults.emplace_back(spec.name, spec.defaultValue);
    }
    setValues(defaults, tr("Reset all parameters to their defaults"));
}

void ConfigDocument::applyChanges(const std::vector<ConfigChange> &changes, bool forward)
{
    for (const ConfigChange &change : changes) {
        setShown(change.name, forward ? change.after : change.before);
        emit parameterChanged(text(change.name));
    }
    emitPendingCount();
}

void ConfigDocument::setShown(const std::string &name, const ParameterValue &value)
{
    m_validation.erase(name);
    m_failures.erase(name);
    const std::optional<ParameterValue> base = baselineValue(name);
    if (base && sameParameterValue(*base, value))
        m_edits.erase(name);
    else
        m_edits[name] = value;
}

void ConfigDocument::dropEditsMatchingBaseline()
{
    for (auto edit = m_edits.begin(); edit != m_edits.end();) {
        const std::optional<ParameterValue> base = baselineValue(edit->first);
        if (base && sameParameterValue(*base, edit->second))
            edit = m_edits.erase(edit);
        else
            ++edit;
    }
}

void ConfigDocument::emitPendingCount()
{
    if (pendingCount() == m_lastPendingCount)
        return;
    m_lastPendingCount = pendingCount();
    emit pendingCountChanged(m_lastPendingCount);
}

// ---- the board ---------------------------------------------------------------

void ConfigDocument::readAll()
{
    if (!isConnected()) {
        emit message(tr("Read all: no connected board"));
        return;
    }
    m_reading = true;
    emit readProgress(0, 0);
    emit readAllRequested(*m_slot);
}

bool ConfigDocument::writePending(QString *error) { return write(pendingNames(), error); }

bool ConfigDocument::write(const QStringList &names, QString *error)
{
    const auto refuse = [this, error](const QString &why) {
        if (error)
            *error = why;
        emit message(why);
        return false;
    };
    if (!isConnected())
        return refuse(tr("Not written: no connected board"));
    if (!m_haveBoardValues)
        return refuse(tr("Not written: read the board's parameters first, so the whole configuration can be checked"));

    std::set<std::string, std::less<>> toWrite;
    for (const QString &name : names) {
        const std::string key = name.toStdString();
        if (m_edits.contains(key) && !m_writing.contains(key))
            toWrite.insert(key);
    }
    if (toWrite.empty())
        return true;
    // The board's configuration after these writes must still be whole.
    if (const ConfigCheckResult checked = checkConfig(valuesWithEdits(toWrite)); checked.hasErrors()) {
        QStringList problems;
        for (const ConfigIssue &issue : checked.errors)
            problems.append(text(issue.message));
        return refuse(tr("Not written: %1").arg(problems.join(QStringLiteral("; "))));
    }

    // Schema order: the array kind before the positions it selects.
    for (const ParameterSpec &spec : schema().parameters()) {
        if (!toWrite.contains(spec.name))
            continue;
        const ParameterValue value = m_edits.at(spec.name);
        m_writing[spec.name] = value;
        m_failures.erase(spec.name);
        emit parameterChanged(text(spec.name));
        emit writeRequested(*m_slot, spec.name, value);
    }
    return true;
}

void ConfigDocument::saveToFlash()
{
    if (!isConnected()) {
        emit message(tr("Save to flash: no connected board"));
        return;
    }
    emit saveRequested(*m_slot);
}

void ConfigDocument::rebootBoard()
{
    if (!isConnected()) {
        emit message(tr("Reboot: no connected board"));
        return;
    }
    emit rebootRequested(*m_slot);
}

void ConfigDocument::boardReadProgress(int slot, int received, int total)
{
    if (slot == m_slot)
        emit readProgress(received, total);
}

void ConfigDocument::boardReadFinished(int slot, bool ok, const QString &error, const ParameterValues &values)
{
    if (slot != m_slot)
        return;
    m_reading = false;
    for (const auto &[name, value] : values)
        m_baseline[name] = value;
    if (ok) {
        m_baseline = values;
        m_haveBoardValues = true;
    }
    dropEditsMatchingBaseline();
    emit valuesReset();
    emitPendingCount();
    emit readFinished(ok, error);
    emit message(ok ? tr("Read %n parameter(s) from the board", nullptr, int(values.size()))
                    : tr("Read all failed: %1").arg(error));
}

void ConfigDocument::boardWriteFinished(int slot, const QString &name, bool ok, const QString &reason,
                                        const std::optional<ParameterValue> &boardValue)
{
    if (slot != m_slot)
        return;
    const std::string key = name.toStdString();
    const auto writing = m_writing.find(key);
    if (writing == m_writing.end())
        return; // not ours (another board, or from before a switch)
    const ParameterValue written = writing->second;
    m_writing.erase(writing);
    if (boardValue)
        m_baseline[key] = *boardValue;
    else if (ok)
        m_baseline[key] = written;

    const auto edit = m_edits.find(key);
    if (edit != m_edits.end() && sameParameterValue(m_baseline[key], edit->second))
        m_edits.erase(edit);
    if (ok) {
        m_flashDirty = true;
        if (const ParameterSpec *spec = schema().find(key);
            spec && spec->rebootRequired && !m_rebootAdvice.contains(name))
            m_rebootAdvice.append(name);
    } else if (m_edits.contains(key)) {
        m_failures[key] = reason;
    }
    emit parameterChanged(name);
    emitPendingCount();
    emit writeFinished(name, ok, reason);
    emit message(ok ? tr("%1: written and verified").arg(name) : tr("%1: write failed: %2").arg(name, reason));
    if (m_fileWrite && m_fileWrite->waiting.erase(key) > 0) {
        if (!ok)
            m_fileWrite->failed.append(name);
        if (m_fileWrite->waiting.empty()) {
            const FileWrite done = *std::exchange(m_fileWrite, std::nullopt);
            QString summary =
                tr("%1: %2 of %3 verified").arg(done.path).arg(done.total - done.failed.size()).arg(done.total);
            if (!done.failed.isEmpty())
                summary += tr("; failed: %1").arg(done.failed.join(QStringLiteral(", ")));
            emit message(summary);
        }
    }
    if (m_writing.empty() && !m_rebootAdvice.isEmpty()) {
        const QStringList advice = std::exchange(m_rebootAdvice, {});
        emit rebootAdvised(advice);
    }
}

void ConfigDocument::boardCommandFinished(int slot, const QString &request, bool ok, const QString &reason)
{
    if (slot != m_slot)
        return;
    const bool save = request == QLatin1String("param_save");
    const bool reboot = request == QLatin1String("reboot");
    if (save && ok)
        m_flashDirty = false;
    emit commandFinished(request, ok, reason);
    if (!ok)
        emit message(tr("%1 failed: %2").arg(save ? tr("Save to flash") : reboot ? tr("Reboot") : request, reason));
    else
        emit message(save     ? tr("Saved to the board's flash")
                     : reboot ? tr("The board is rebooting; reading its parameters again")
                              : tr("%1 done").arg(request));
    // After a reboot the board runs on its flash: what it holds may differ.
    if (reboot && ok)
        readAll();
}

void ConfigDocument::boardValuesChanged(int slot, const ParameterValues &changed)
{
    if (slot != m_slot)
        return;
    std::vector<std::string> names;
    for (const auto &[name, value] : changed) {
        const auto known = m_baseline.find(name);
        if (known != m_baseline.end() && known->second == value)
            continue; // this document's own answer brought it already
        m_baseline[name] = value;
        names.push_back(name);
    }
    if (names.empty())
        return;
    dropEditsMatchingBaseline();
    for (const std::string &name : names)
        emit parameterChanged(text(name));
    emitPendingCount();
}

void ConfigDocument::observe(ParameterService &parameters)
{
    connect(this, &ConfigDocument::readAllRequested, this, [this, &parameters](int slot) {
        parameters.board(slot).readAll(
            this,
            [this, slot](const ParameterReply &reply) {
                boardReadFinished(slot, reply.ok, reply.reason, reply.values);
            },
            [this, slot](int received, int total) { boardReadProgress(slot, received, total); });
    });
    connect(this, &ConfigDocument::writeRequested, this,
            [this, &parameters](int slot, const std::string &name, const ParameterValue &value) {
                parameters.board(slot).write(name, value, this, [this, slot](const ParameterReply &reply) {
                    boardWriteFinished(slot, text(reply.name), reply.ok, reply.reason, reply.boardValue);
                });
            });
    const auto command = [this, &parameters](int slot, ParameterRequest request) {
        const auto answered = [this, slot](const ParameterReply &reply) {
            boardCommandFinished(slot, reply.command, reply.ok, reply.reason);
        };
        if (request == ParameterRequest::Save)
            parameters.board(slot).save(this, answered);
        else
            parameters.board(slot).reboot(this, answered);
    };
    connect(this, &ConfigDocument::saveRequested, this, [command](int slot) { command(slot, ParameterRequest::Save); });
    connect(this, &ConfigDocument::rebootRequested, this,
            [command](int slot) { command(slot, ParameterRequest::Reboot); });
    connect(&parameters, &ParameterService::valuesChanged, this, &ConfigDocument::boardValuesChanged);
}

// ---- files -------------------------------------------------------------------

ConfigFile ConfigDocument::toFile() const { return makeConfigFile(values(), m_identity.boardId, m_identity.firmware); }

void ConfigDocument::markSaved(const ConfigFile &saved, const QString &path)
{
    m_filePath = path;
    if (!isOnline()) {
        // Offline the file is the document: what was saved is the baseline.
        for (const auto &[name, value] : saved.parameters)
            m_baseline[name] = value;
        dropEditsMatchingBaseline();
        m_failures.clear();
        emit valuesReset();
        emitPendingCount();
        emit message(tr("Saved to %1").arg(path));
        return;
    }
    emit message(
        hasPendingWrites()
            ? tr("Saved to %1, with %n edit(s) not yet written to the board", nullptr, pendingCount()).arg(path)
            : tr("Saved to %1").arg(path));
}

void ConfigDocument::openFileOffline(const ConfigFile &file, const QString &path)
{
    ParameterValues baseline = schemaDefaults();
    for (const auto &[name, value] : file.parameters)
        baseline[name] = value;
    m_baseline = std::move(baseline);
    m_identity = ConfigBoardIdentity{file.boardId, file.firmware};
    m_edits.clear();
    m_writing.clear();
    m_failures.clear();
    m_validation.clear();
    m_undo.clear();
    m_filePath = path;
    emit boardChanged();
    emit valuesReset();
    emitPendingCount();
    emit message(tr("Opened %1 (%n parameter(s))", nullptr, int(file.parameters.size())).arg(path));
}

ConfigDiff ConfigDocument::diffAgainstBoard(const ConfigFile &file) const { return diffConfig(m_baseline, file); }

QStringList ConfigDocument::fileWarnings(const ConfigFile &file) const
{
    QStringList warnings;
    if (m_identity.boardId) {
        if (!file.boardId)
            warnings.append(tr("The file names no board (it was written offline)."));
        else if (*file.boardId != *m_identity.boardId)
            warnings.append(
                tr("The file is from board %1; this is board %2.").arg(*file.boardId).arg(*m_identity.boardId));
    }
    if (!file.firmware.empty() && !m_identity.firmware.empty() && file.firmware != m_identity.firmware)
        warnings.append(tr("The file was written by firmware %1; this board runs %2.")
                            .arg(text(file.firmware), text(m_identity.firmware)));
    if (const ParameterSpec *kind = schema().find("array.kind"); kind && !file.arrayKind.empty()) {
        const std::optional<ParameterValue> boardKind = baselineValue(kind->name);
        if (boardKind && text(ParameterSchema::formatValue(*kind, *boardKind)) != text(file.arrayKind))
            warnings.append(tr("The file is for an %1 array; this board has %2.")
                                .arg(text(file.arrayKind), parameterDisplayText(*kind, *boardKind)));
    }
    for (const std::string &warning : file.warnings)
        warnings.append(text(warning));
    return warnings;
}

bool ConfigDocument::applyFileRows(const ConfigDiff &diff, const QStringList &names, const QString &path,
                                   QString *error)
{
    std::vector<std::pair<std::string, ParameterValue>> values;
    QStringList applied;
    for (const ConfigDiffEntry &entry : diff.entries) {
        if (entry.state != ConfigDiffState::Changed || !entry.target || !names.contains(text(entry.name)))
            continue;
        values.emplace_back(entry.name, *entry.target);
        applied.append(text(entry.name));
    }
    if (values.empty()) {
        if (error)
            *error = tr("No rows to apply");
        return false;
    }
    if (!setValues(values, tr("Apply %n row(s) of %1", nullptr, int(values.size())).arg(path))) {
        if (error)
            *error = tr("The file's values were refused");
        return false;
    }
    m_filePath = path;
    if (!isConnected())
        return true;
    if (!write(applied, error))
        return false;
    FileWrite batch{path, {}, 0, {}};
    for (const QString &name : applied) {
        if (m_writing.contains(name.toStdString()))
            batch.waiting.insert(name.toStdString());
    }
    batch.total = int(batch.waiting.size());
    m_fileWrite = std::move(batch);
    return true;
}

} // namespace reloki
