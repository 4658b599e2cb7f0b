#pragma once

#include "CalibrationRun.h"

#include <QObject>
#include <QString>

namespace reloki {

class ParameterService;
class Pipeline;
class PipelineHost;

/// Calibration capture from the window, in the pipeline thread, one at a
/// time (a new one ends the last): reads the board's parameters (the
/// "before" of the result), then feeds every RPP sample and sweep cell
/// marker of the board to a CalibrationRun.
class CalibrationService : public QObject {
    Q_OBJECT
public:
    CalibrationService(PipelineHost &host, ParameterService &parameters, QObject *parent = nullptr);

    /// progressed() follows a few times a second, then one finished() with
    /// the computed result or one failed() with the reason (no board, the
    /// board went away, a second neighbour, ...).
    void start(int slot, const reloki::CalibrationCollectorOptions &options);
    /// Ends the running calibration; nothing about it follows.
    void cancel();

signals:
    void progressed(const reloki::CalibrationProgress &progress);
    void finished(int slot, const reloki::CalibrationResult &result);
    void failed(int slot, const QString &reason);

private:
    /// Pipeline thread only: ends the running calibration without a word.
    void end();

    PipelineHost &m_host;
    ParameterService &m_parameters;
    CalibrationRun *m_run = nullptr; ///< pipeline thread only, a child of the pipeline
};

} // namespace reloki
