#include "Commands.h"

#include "Angles.h"
#include "BiasCalibration.h"
#include "BoardEstimator.h"
#include "BoardTask.h"
#include "CalibrationCollector.h"
#include "CalibrationResult.h"
#include "CalibrationRun.h"
#include "CliCommon.h"
#include "CommandOptions.h"
#include "Direction.h"
#include "ParameterWrites.h"

#include <QCommandLineParser>

#include <cmath>
#include <cstdio>
#include <optional>

namespace reloki::cli {

namespace {

const QString kCommand = QStringLiteral("calibrate");

constexpr int kDefaultReadings = 200;
constexpr int kDefaultWarmUp = 10;
constexpr double kDefaultTimeoutS = 120.0;

struct CalibrateOptions {
    QString port;
    CalibrationCollectorOptions collector;
    bool write = false;
    bool save = false;
    double timeoutS = kDefaultTimeoutS;
};

QString degrees(double radians) { return QString::number(radToDeg(radians), 'f', 2); }

QString centimetres(double metres) { return QString::number(metres * 100.0, 'f', 2); }

QString signedCentimetres(double metres)
{
    return (metres >= 0.0 ? QStringLiteral("+") : QString()) + centimetres(metres);
}

/// A row's reader: a whole number in [minimum, maximum] (the option not
/// given: left as it is) into `field(options)`.
template <class Field>
CommandOptions<CalibrateOptions>::Reader boundedInt(const QCommandLineOption &option, int minimum, int maximum,
                                                    Field field)
{
    return
        [option, minimum, maximum, field](const QCommandLineParser &parser, CalibrateOptions &options) -> OptionCheck {
            if (!parser.isSet(option))
                return std::nullopt;
            bool ok = false;
            const int value = parser.value(option).trimmed().toInt(&ok);
            if (!ok || value < minimum || value > maximum)
                return refuse(QStringLiteral("--%1 must be a whole number within %2..%3, got '%4'")
                                  .arg(option.names().first())
                                  .arg(minimum)
                                  .arg(maximum)
                                  .arg(parser.value(option)));
            field(options, value);
            return std::nullopt;
        };
}

OptionCheck readDirection(const QString &text, CalibrationPose &pose)
{
    const QStringList parts = text.split(QLatin1Char(','));
    if (parts.size() != 2)
        return refuse(QStringLiteral("--direction takes AZ_DEG,EL_DEG, got '%1'").arg(text));
    const std::optional<double> azimuth = parseFiniteNumber(parts[0]);
    const std::optional<double> elevation = parseFiniteNumber(parts[1]);
    if (!azimuth || !elevation || *elevation < -90.0 || *elevation > 90.0)
        return refuse(
            QStringLiteral("--direction takes AZ_DEG,EL_DEG with the elevation within -90..90, got '%1'").arg(text));
    pose.direction = directionFromAzEl(degToRad(*azimuth), degToRad(*elevation));
    return std::nullopt;
}

CommandOptions<CalibrateOptions> calibrateOptions()
{
    const QCommandLineOption port = boardPortOption();
    const QCommandLineOption readings = makeOption(
        "readings", QStringLiteral("Readings to use after the warm-up (default %1).").arg(kDefaultReadings), "N");
    const QCommandLineOption warmUp = makeOption(
        "warm-up", QStringLiteral("First usable readings to discard (default %1).").arg(kDefaultWarmUp), "N");
    const QCommandLineOption direction =
        makeOption("direction",
                   QStringLiteral("Fixed pose: the neighbour's azimuth and elevation in the board frame, degrees (for "
                                  "a board that sends no cell markers)."),
                   "AZ_DEG,EL_DEG");
    const QCommandLineOption distance = makeOption(
        "distance",
        QStringLiteral("Fixed pose: the true distance to the neighbour in metres; calibrates the range offset."), "M");
    const QCommandLineOption neighbour = makeOption(
        "neighbour", QStringLiteral("Use only this neighbour's RPPs (needed when several are heard)."), "ID");
    const QCommandLineOption write =
        makeOption("write", QStringLiteral("Write the calibrated values to the board, each verified by read-back."));
    const QCommandLineOption save =
        makeOption("save", QStringLiteral("With --write: save the parameters to flash once all are verified."));
    const QCommandLineOption timeout = makeOption(
        "timeout",
        QStringLiteral("Give up when the readings are not in after S seconds (default %1).").arg(kDefaultTimeoutS),
        "S");

    CommandOptions<CalibrateOptions> options(
        kCommand,
        QStringLiteral("Calibrate the board's six per-pair phase biases (and its TWR range offset) from readings at "
                       "known poses: the board's sweep cell markers, or a fixed pose given with --direction and/or "
                       "--distance. Prints the biases and the bearing error before and after on the same readings; "
                       "--write writes them, verified by read-back."));
    options.add(port, [port](const QCommandLineParser &parser, CalibrateOptions &settings) {
        settings.port = parser.value(port);
        return requirePort(parser, port);
    });
    options.add(readings, boundedInt(readings, 1, 1000000, [](CalibrateOptions &o, int n) {
                    o.collector.readings = static_cast<std::size_t>(n);
                }));
    options.add(warmUp, boundedInt(warmUp, 0, 100000, [](CalibrateOptions &o, int n) {
                    o.collector.warmUp = static_cast<std::size_t>(n);
                }));
    options.add({direction, distance},
                [direction, distance](const QCommandLineParser &parser, CalibrateOptions &settings) -> OptionCheck {
                    if (!parser.isSet(direction) && !parser.isSet(distance))
                        return std::nullopt;
                    CalibrationPose pose;
                    if (parser.isSet(direction)) {
                        if (OptionCheck refusal = readDirection(parser.value(direction), pose))
                            return refusal;
                    }
                    if (parser.isSet(distance)) {
                        pose.distanceM = parseFiniteNumber(parser.value(distance));
                        if (!pose.distanceM || *pose.distanceM <= 0.0 || *pose.distanceM > 1000.0)
                            return refuse(
                                QStringLiteral("--distance must be a distance in metres within 0..1000, got '%1'")
                                    .arg(parser.value(distance)));
                    }
                    settings.collector.fixedPose = pose;
                    return std::nullopt;
                });
    options.add(neighbour, boundedInt(neighbour, 1, 65534, [](CalibrateOptions &o, int id) {
                    o.collector.neighbour = static_cast<std::uint16_t>(id);
                }));
    options.add({write, save}, [write, save](const QCommandLineParser &parser, CalibrateOptions &settings) {
        settings.write = parser.isSet(write);
        settings.save = parser.isSet(save);
        if (settings.save && !settings.write)
            return refuse(QStringLiteral("--save saves what --write writes: give both"));
        return OptionCheck();
    });
    options.add(timeout, [timeout](const QCommandLineParser &parser, CalibrateOptions &settings) -> OptionCheck {
        if (!parser.isSet(timeout))
            return std::nullopt;
        const std::optional<double> seconds = parseFiniteNumber(parser.value(timeout));
        if (!seconds || *seconds <= 0.0 || *seconds > 86400.0)
            return refuse(
                QStringLiteral("--timeout must be seconds within 0..86400, got '%1'").arg(parser.value(timeout)));
        settings.timeoutS = *seconds;
        return std::nullopt;
    });
    return options;
}

/// What `reloki calibrate` tells the user to do, in terms of its options.
CalibrationRemedies commandRemedies(const QString &port)
{
    return CalibrationRemedies{
        QStringLiteral("turn it on with 'reloki config set --port %1 report.raw_iq true'").arg(port),
        QStringLiteral(" of --direction/--distance: leave them out to calibrate from the sweep"),
        QStringLiteral("say which one is at the known pose with --neighbour ID"),
        QStringLiteral("for a neighbour at a fixed pose give --direction AZ_DEG,EL_DEG (and --distance M)"),
    };
}

QString posesText(const std::optional<CalibrationPose> &fixedPose)
{
    if (!fixedPose)
        return QStringLiteral("poses from the board's sweep cell markers");
    QStringList parts;
    if (fixedPose->direction) {
        const AzEl azEl = azElFromDirection(*fixedPose->direction);
        parts.append(QStringLiteral("az %1 deg, el %2 deg").arg(degrees(azEl.azimuth), degrees(azEl.elevation)));
    }
    if (fixedPose->distanceM)
        parts.append(QStringLiteral("%1 m").arg(*fixedPose->distanceM));
    return QStringLiteral("fixed pose ") + parts.join(QStringLiteral(", "));
}

void printResult(const CalibrationResult &result)
{
    QString from = QStringLiteral("%1 readings from neighbour %2").arg(result.readings).arg(result.neighbour);
    if (result.fromSweep)
        from += QStringLiteral(" over %1 sweep cells").arg(result.cellsUsed);
    printLine(from + QStringLiteral(" (%1 warm-up discarded, %2 without a measurement skipped)")
                         .arg(result.warmUpDiscarded)
                         .arg(result.withoutMeasurement));

    if (const std::optional<BiasCalibrationResult> &biases = result.biases) {
        printLine(QStringLiteral("pair   bias now   calibrated   change (deg)"));
        for (std::size_t pair = 0; pair < kPairCount; ++pair) {
            const double now = biases->nowRad[pair];
            const double found = biases->calibratedRad[pair];
            printLine(QStringLiteral("%1  %2  %3  %4")
                          .arg(QString::fromStdString(pairLabel(pair)), -5)
                          .arg(degrees(now), 9)
                          .arg(degrees(found), 11)
                          .arg(degrees(wrapAngle(found - now)), 8));
        }
        const auto summary = [](const BearingErrorSummary &s) {
            return QStringLiteral("median %1 deg, p90 %2 deg, %3 without a bearing")
                .arg(QString::number(s.medianDeg, 'f', 2), QString::number(s.p90Deg, 'f', 2))
                .arg(s.withoutBearing);
        };
        printLine(QStringLiteral("bearing error before (biases now): ") + summary(biases->before));
        printLine(QStringLiteral("bearing error after (calibrated):  ") + summary(biases->after));
    }
    if (const std::optional<RangeOffsetCalibration> &range = result.range) {
        printLine(QStringLiteral("range offset: now %1 cm, calibrated %2 cm; median range error %3 cm -> %4 cm, "
                                 "p90 |error| %5 cm -> %6 cm")
                      .arg(centimetres(result.rangeOffsetNowM), centimetres(range->offsetM),
                           signedCentimetres(range->medianErrorBeforeM), signedCentimetres(range->medianErrorAfterM),
                           centimetres(range->p90AbsErrorBeforeM), centimetres(range->p90AbsErrorAfterM)));
    }
    std::fflush(stdout);
}

/// One calibration on a connected board: read its parameters, run the
/// capture (device/CalibrationRun), print, and write when asked.
class Calibration : public QObject {
public:
    Calibration(BoardTask &task, CalibrateOptions options)
        : m_task(task), m_options(std::move(options)),
          m_run(m_task.session(), m_options.collector, commandRemedies(m_options.port))
    {
        m_run.setTimeout(m_options.timeoutS);
        connect(&m_run, &CalibrationRun::failed, this, &Calibration::fail);
        connect(&m_run, &CalibrationRun::finished, this, &Calibration::onResult);
    }

    /// Starts the capture with the board's parameters as read.
    void start(const ParameterValues &values)
    {
        m_run.start(values);
        if (!m_run.isRunning())
            return;
        const std::optional<proto::BoardInfo> &info = m_task.session().boardInfo();
        const EstimationSettings &settings = m_run.estimator().settings();
        printLine(QStringLiteral("board %1, channel %2, %3 array; %4")
                      .arg(info ? QString::number(info->boardId) : QStringLiteral("(unknown)"))
                      .arg(settings.geometry.carrier().channel)
                      .arg(QString::fromUtf8(arrayKindName(settings.geometry.kind()).data()),
                           posesText(m_options.collector.fixedPose)));
        printLine(QStringLiteral("collecting %1 readings after a warm-up of %2 (at most %3 s)")
                      .arg(m_options.collector.readings)
                      .arg(m_options.collector.warmUp)
                      .arg(m_options.timeoutS));
        std::fflush(stdout);
    }

private:
    void fail(const QString &message)
    {
        printError(kCommand, message);
        m_task.finish(ExitDataError);
    }

    void onResult(const CalibrationResult &result)
    {
        printResult(result);
        if (!m_options.write) {
            printLine(QStringLiteral("not written (--write writes them)"));
            m_task.finish(ExitOk);
            return;
        }
        Result<std::vector<ParameterWrite>> writes = checkedParameterWrites(calibrationWrites(result));
        if (!writes) {
            fail(QString::fromStdString(writes.error()) + QStringLiteral("; nothing was written"));
            return;
        }
        const std::size_t total = writes->size();
        const bool save = m_options.save;
        m_task.writeAll(std::move(writes).value(), [this, total, save](const std::vector<std::string> &failed) {
            printLine(QStringLiteral("verified %1 of %2").arg(total - failed.size()).arg(total));
            m_task.finishAfterWrites(failed, save);
        });
    }

    BoardTask &m_task;
    CalibrateOptions m_options;
    CalibrationRun m_run;
};

} // namespace

int runCalibrateCommand(const QStringList &arguments)
{
    return calibrateOptions().run(arguments, [](CalibrateOptions &options) {
        BoardTask task(options.port, kCommand);
        Calibration calibration(task, std::move(options));
        return task.execWithValues([&calibration](const ParameterValues &values) { calibration.start(values); });
    });
}

} // namespace reloki::cli
