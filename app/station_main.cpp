// reloki-station: the composition root of the GUI.

#include "CliCommon.h"
#include "ImageStats.h"
#include "MainWindow.h"
#include "ViewExport.h"
#include "PipelineHost.h"
#include "ReplayService.h"
#include "ReplayMemoryBench.h"
#include "RunLimit.h"
#include "SceneView.h"
#include "SessionReader.h"
#include "StationBench.h"
#include "StationOptions.h"
#include "StationState.h"

#include <QApplication>
#include <QIcon>
#include <QImage>
#include <QMessageBox>
#include <QSettings>
#include <QElapsedTimer>
#include <QTimer>

#include <cstdio>
#include <memory>
#include <unistd.h>

namespace {

using namespace reloki;

void printError(const QString &message) { std::fprintf(stderr, "reloki-station: %s\n", qPrintable(message)); }

// A refusal of what the window was asked to open or of the command line.
// Printed; a recording opened from a desktop launcher or a file manager has
// no terminal to show it, so there it also waits in a message box until the
// user has read it (once there is an application to show one). A command
// line, config or layout mistake is printed only: scripts and tests that run
// the station read it there and must not be held by a box.
enum class Refusal { Printed, PrintedAndShown };
void refuseInput(const QString &what, const QString &problem, const char *hint = nullptr,
                 Refusal refusal = Refusal::Printed)
{
    printError(problem);
    if (hint)
        std::fputs(hint, stderr);
    if (refusal == Refusal::Printed || isatty(STDERR_FILENO) ||
        !qobject_cast<QApplication *>(QCoreApplication::instance()))
        return;
    QMessageBox box(QMessageBox::Critical, QCoreApplication::applicationName(), what, QMessageBox::Close);
    box.setInformativeText(problem);
    box.exec();
}

// Exit status of a --screenshot run: 0 saved, 1 not written, 3 saved but the
// 3D view showed nothing (kept on disk so the failure can be looked at).
int saveScreenshot(MainWindow &window, const QString &file)
{
    int status = 0;
    if (window.sceneView()) {
        const ImageStats stats = ImageStats::of(window.grabSceneImage());
        if (!stats.looksRendered()) {
            printError(QStringLiteral("the 3D view rendered nothing (%1% of it one colour, %2% foreground, mean "
                                      "level %3)")
                           .arg(stats.dominantShare * 100.0, 0, 'f', 1)
                           .arg(stats.foregroundShare * 100.0, 0, 'f', 2)
                           .arg(stats.meanLevel, 0, 'f', 0));
            status = 3;
        }
    }
    const QImage image = window.grabWindowImage();
    if (const QString error = ViewExport::savePng(image, file); !error.isEmpty()) {
        printError(QStringLiteral("cannot write screenshot to %1: %2").arg(file, error));
        return 1;
    }
    return status;
}

// Whether QApplication can be expected to find a display. Qt aborts when
// it cannot, so a run that is sure to fail is told apart first: no -platform
// or -display option, a platform that needs one (xcb or wayland, Qt's
// choices when none is named) and neither DISPLAY nor WAYLAND_DISPLAY set.
bool displayExpected(const QStringList &arguments)
{
    for (const QString &argument : arguments) {
        if (argument == QLatin1String("-platform") || argument.startsWith(QLatin1String("-platform=")) ||
            argument == QLatin1String("-display"))
            return true;
    }
    const QString platform = qEnvironmentVariable("QT_QPA_PLATFORM");
    if (!platform.isEmpty() && !platform.startsWith(QLatin1String("xcb")) &&
        !platform.startsWith(QLatin1String("wayland")))
        return true;
    return qEnvironmentVariableIsSet("DISPLAY") || qEnvironmentVariableIsSet("WAYLAND_DISPLAY");
}

// A mistaken command line: its reason and where to look, exit status 2.
int refuseOptions(const QString &reason)
{
    refuseInput(QCoreApplication::translate("main", "The command line cannot be used."), reason,
                "Try 'reloki-station --help'.\n");
    return 2;
}

QIcon stationIcon()
{
    QIcon icon;
    for (int size : {32, 48, 64, 128, 256})
        icon.addFile(QStringLiteral(":/reloki/icons/reloki-station-%1.png").arg(size), QSize(size, size));
    return icon;
}

/// --help and --version, and a run sure to fail for want of a display:
/// the exit status when the run ends here.
std::optional<int> answerBeforeDisplay(int &argc, char **argv)
{
    // They are answered before any display is opened, so on a machine
    // without one too. Every other run is parsed once
    // QApplication has taken its own options (-platform, -style, ...),
    // unless there is no display to open: then a mistaken option, or the
    // missing display, is an error here rather than Qt's abort.
    const QCoreApplication parsing(argc, argv);
    const StationOptions::Parsed early = StationOptions::parse(QCoreApplication::arguments());
    if (early.action == StationOptions::Action::ShowHelp || early.action == StationOptions::Action::ShowVersion) {
        std::fputs(qPrintable(early.text + QLatin1Char('\n')), stdout);
        return 0;
    }
    if (!displayExpected(QCoreApplication::arguments())) {
        if (early.action == StationOptions::Action::Fail)
            return refuseOptions(early.text);
        printError(QStringLiteral("no display to open the window on (neither DISPLAY nor WAYLAND_DISPLAY is "
                                  "set); on a machine without one run it under xvfb-run, as scripts/run does"));
        return 1;
    }
    return std::nullopt;
}

/// The boards the pipeline runs: the bench load, a replay's
/// re-estimation, the simulated set or the serial ports. The exit status
/// when the options cannot be used.
std::optional<int> addBoards(PipelineHost &pipeline, const StationOptions &options)
{
    if (options.bench) {
        StationBench::addBoards(pipeline, *options.bench);
    } else if (options.replaying()) {
        // The window's replay bar opens the recording's boards; a
        // re-estimation config is read here, before any window shows.
        const Result<cli::ReestimationOverrides> overrides = cli::reestimationOverrides(
            options.reestimateConfig, options.reestimateMethod, options.reestimateCorrection);
        if (!overrides) {
            refuseInput(QCoreApplication::translate("main", "The re-estimation options cannot be used."),
                        QString::fromStdString(overrides.error()));
            return 2;
        }
        for (const QString &warning : overrides->warnings)
            printError(warning);
        pipeline.replay().setOverrides(overrides->values);
        pipeline.replay().setCorrection(overrides->correction);
    } else if (options.simulated()) {
        // Every board of the paper scenario, the static receiver first.
        sim::SimLinkSettings settings;
        for (const std::uint16_t id : settings.scenario.stationBoards()) {
            settings.boardId = id;
            pipeline.addSimulatedBoard(settings);
        }
    } else {
        for (const QString &port : options.ports) {
            SerialLinkSettings settings;
            settings.portName = port;
            pipeline.addSerialBoard(settings);
        }
    }

    return std::nullopt;
}

/// The quit timer and the layout; the exit status when one of them fails.
std::optional<int> prepareWindow(MainWindow &window, const StationOptions &options, bool scripted)
{
    // Timed from here, before a layout is applied, so that whatever the
    // layout holds the run still ends on time.
    if (options.quitAfterSeconds) {
        const int delayMs = static_cast<int>(*options.quitAfterSeconds * 1000.0);
        QTimer::singleShot(delayMs, &window, [&window, &options] {
            const int status = !options.screenshotFile.isEmpty() ? saveScreenshot(window, options.screenshotFile) : 0;
            QCoreApplication::exit(status);
        });
    }

    // No array is drawn until a board (or the recording) reports its own:
    // one the station made up would read as the board's.

    // A screenshot or bench run (scripted, above) starts from the defaults
    // (or --layout) and leaves the remembered session alone.
    if (!options.layoutFile.isEmpty()) {
        QString error;
        if (!window.loadLayoutFile(options.layoutFile, &error)) {
            refuseInput(QCoreApplication::translate("main", "The layout cannot be used."), error);
            return 2;
        }
    } else if (!scripted) {
        const QSettings session;
        QString error;
        if (session.contains(QStringLiteral("layout/format")) && !window.restoreLayout(session, &error))
            printError(QStringLiteral("ignoring the remembered layout: %1").arg(error));
    }

    return std::nullopt;
}

/// Shows the window and runs it, with the bench asked for, to its exit
/// status; the remembered session is saved after an unscripted run, and
/// the pipeline stopped while the benches still watch it.
int runWindow(MainWindow &window, PipelineHost &pipeline, const StationState &state, const StationOptions &options,
              SceneBackend backend, bool scripted)
{
    window.show();

    std::unique_ptr<StationBench> bench;
    if (options.bench) {
        bench = std::make_unique<StationBench>(window, state, *options.bench);
        QObject::connect(bench.get(), &StationBench::finished, &window, [&bench, &options] {
            const StationBenchReport &report = bench->report();
            std::fputs(qPrintable(report.table()), stdout);
            if (options.bench->json)
                std::fputs(qPrintable(report.json() + QLatin1Char('\n')), stdout);
            std::fflush(stdout);
            if (!report.measuredAnything())
                printError(QStringLiteral("the bench saw no sample reach the screen: nothing was measured"));
            QCoreApplication::exit(report.measuredAnything() ? 0 : 1);
        });
        bench->start();
    }
    std::unique_ptr<ReplayMemoryBench> replayBench;
    if (options.replayBench && window.replayController()) {
        replayBench = std::make_unique<ReplayMemoryBench>(window, *window.replayController(), state,
                                                          options.replayBench->passes, backend == SceneBackend::OpenGl);
        QObject::connect(replayBench.get(), &ReplayMemoryBench::finished, &window, [&replayBench, &options] {
            const ReplayMemoryReport &report = replayBench->report();
            std::fputs(qPrintable(report.table()), stdout);
            if (options.replayBench->json)
                std::fputs(qPrintable(report.json() + QLatin1Char('\n')), stdout);
            std::fflush(stdout);
            if (!report.finished)
                printError(QStringLiteral("the replay did not reach the end of %1").arg(report.path));
            QCoreApplication::exit(report.finished ? 0 : 1);
        });
        replayBench->start();
    }

    const int status = QApplication::exec();
    if (!scripted) {
        QSettings session;
        window.saveLayout(session);
    }
    QElapsedTimer shutdownClock;
    shutdownClock.start();
    if (!pipeline.shutdown())
        printError(QStringLiteral("the pipeline did not stop within %1 ms").arg(PipelineHost::kShutdownTimeoutMs));
    if (qEnvironmentVariableIsSet("RELOKI_REPORT_SHUTDOWN"))
        std::fprintf(stderr, "reloki-station: shutdown took %lld ms\n",
                     static_cast<long long>(shutdownClock.elapsed()));
    return status;
}

} // namespace

int main(int argc, char **argv)
{
    QCoreApplication::setOrganizationName(QStringLiteral("ReLoki"));
    QCoreApplication::setApplicationName(QStringLiteral("ReLoki Station"));
    QCoreApplication::setApplicationVersion(QStringLiteral(RELOKI_VERSION));
    if (const std::optional<int> status = answerBeforeDisplay(argc, argv))
        return *status;
    SceneView::prepareApplication();
    QApplication app(argc, argv);
    QGuiApplication::setDesktopFileName(QStringLiteral("reloki-station"));
    QApplication::setWindowIcon(stationIcon());

    const StationOptions::Parsed parsed = StationOptions::parse(QCoreApplication::arguments());
    switch (parsed.action) {
    case StationOptions::Action::ShowHelp:
    case StationOptions::Action::ShowVersion:
        std::fputs(qPrintable(parsed.text + QLatin1Char('\n')), stdout);
        return 0;
    case StationOptions::Action::Fail:
    case StationOptions::Action::Run:
        break;
    }
    const StationOptions &options = parsed.options;
    // A screenshot or bench run is a scripted one: it starts from the
    // defaults (or --layout) so that what it shows does not depend on the
    // last session, and it leaves the remembered session alone.
    const bool scripted = !options.screenshotFile.isEmpty() || options.bench || options.replayBench;

    // SIGINT and SIGTERM end the window as Quit does, without asking (a
    // recording is closed cleanly on the way out). Polled from the event
    // loop, started before any work, so a signal that comes while the
    // window is being built is honoured as soon as exec() turns. A
    // scripted run it cuts short has saved or measured nothing: status 1.
    RunLimit stopSignals(
        cli::installStopSignalHandlers(), 0.0,
        [scripted](const QString &) { QCoreApplication::exit(scripted ? 1 : 0); }, 100);
    stopSignals.start();
    // Refused once a stop signal can close the refusal's message box.
    if (parsed.action == StationOptions::Action::Fail)
        return refuseOptions(parsed.text);

    // A recording that cannot be replayed is refused before any window
    // shows (the file is opened again, by the pipeline thread, to play it).
    // The whole file is checked: damage mid-way would otherwise stop the
    // replay there.
    if (options.replaying()) {
        const auto reader = SessionReader::open(options.replayFile);
        if (const std::optional<Error> problem = reader ? (*reader)->checkIntegrity() : Error{reader.error()}) {
            refuseInput(QCoreApplication::translate("main", "The recording cannot be replayed."),
                        QString::fromStdString(problem->message), nullptr, Refusal::PrintedAndShown);
            return 1;
        }
    }

    QString placeholderReason;
    const SceneBackend backend =
        SceneView::isSupported(&placeholderReason) ? SceneBackend::OpenGl : SceneBackend::Placeholder;
    if (backend == SceneBackend::Placeholder)
        printError(QStringLiteral("3D view disabled: %1").arg(placeholderReason));

    // The composition: one state, written by the pipeline in its thread and
    // read by the window through snapshots.
    StationState state;
    PipelineHost pipeline(state);
    if (const std::optional<int> status = addBoards(pipeline, options))
        return *status;

    MainWindow window(options, state, pipeline, backend, placeholderReason);

    if (const std::optional<int> status = prepareWindow(window, options, scripted))
        return *status;
    return runWindow(window, pipeline, state, options, backend, scripted);
}
