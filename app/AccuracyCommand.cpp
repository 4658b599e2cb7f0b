#include "Commands.h"

#include "AccuracyReport.h"
#include "Angles.h"
#include "ArrayGeometry.h"
#include "CliCommon.h"

#include <QCommandLineParser>

#include <cmath>
#include <cstdio>
#include <string>

namespace reloki::cli {

namespace {

const QString kCommand = QStringLiteral("accuracy");

// Enough for any report a person waits for, and far from memory trouble
// (a reading is about 64 bytes).
constexpr qulonglong kMaxDirections = 10000000;

std::string figure(double value, int decimals)
{
    if (!std::isfinite(value))
        return "-";
    char text[32];
    std::snprintf(text, sizeof text, "%.*f", decimals, value);
    return text;
}

std::string ratio(double value, double reference)
{
    return reference > 0.0 && std::isfinite(value) && std::isfinite(reference) ? figure(value / reference, 2) : "-";
}

void printTable(const std::vector<MethodAccuracy> &figures)
{
    const MethodAccuracy *paper = nullptr;
    for (const MethodAccuracy &method : figures) {
        if (method.method == AccuracyMethod::Paper)
            paper = &method;
    }
    const bool ratios = paper && figures.size() > 1;
    std::printf("%-8s %10s %9s %9s %11s", "method", "median_deg", "p90_deg", "p99_deg", "no_bearing");
    if (ratios)
        std::printf(" %12s %9s %9s", "median/paper", "p90/paper", "p99/paper");
    std::printf("\n");
    for (const MethodAccuracy &method : figures) {
        std::printf("%-8s %10s %9s %9s %11s", std::string(accuracyMethodName(method.method)).c_str(),
                    figure(method.medianDeg, 3).c_str(), figure(method.p90Deg, 3).c_str(),
                    figure(method.p99Deg, 3).c_str(), figure(method.noBearingRate, 4).c_str());
        if (ratios)
            std::printf(" %12s %9s %9s", ratio(method.medianDeg, paper->medianDeg).c_str(),
                        ratio(method.p90Deg, paper->p90Deg).c_str(), ratio(method.p99Deg, paper->p99Deg).c_str());
        std::printf("\n");
    }
    // The bound is the same for every method: the figures of an efficient
    // unbiased estimator on these readings.
    const MethodAccuracy &any = figures.front();
    std::printf("%-8s %10s %9s %9s %11s", "crlb", figure(any.crlbMedianDeg, 3).c_str(),
                figure(any.crlbP90Deg, 3).c_str(), figure(any.crlbP99Deg, 3).c_str(), "-");
    if (ratios)
        std::printf(" %12s %9s %9s", ratio(any.crlbMedianDeg, paper->medianDeg).c_str(),
                    ratio(any.crlbP90Deg, paper->p90Deg).c_str(), ratio(any.crlbP99Deg, paper->p99Deg).c_str());
    std::printf("\n");
}

} // namespace

int runAccuracyCommand(const QStringList &arguments)
{
    QCommandLineParser parser;
    parser.setApplicationDescription(QStringLiteral(
        "The bearing estimators on simulated readings: N directions uniform on the sphere, per-antenna phases with "
        "independent Gaussian noise and a random common phase, no distortion. Per method the median, p90 and p99 "
        "great-circle error over the readings with a bearing, the no-bearing rate, and the Cramer-Rao bound."));
    const QCommandLineOption arrayOption(QStringLiteral("array"), QStringLiteral("rta or orthogonal (default rta)."),
                                         QStringLiteral("rta|orthogonal"), QStringLiteral("rta"));
    const QCommandLineOption methodOption(QStringLiteral("method"),
                                          QStringLiteral("paper, exact, ml or all side by side (default all)."),
                                          QStringLiteral("paper|exact|ml|all"), QStringLiteral("all"));
    const QCommandLineOption noiseOption(
        QStringLiteral("noise-deg"), QStringLiteral("Per-antenna phase noise, standard deviation in deg (default 4)."),
        QStringLiteral("S"), QStringLiteral("4"));
    const QCommandLineOption countOption(QStringLiteral("n"), QStringLiteral("Number of directions (default 10000)."),
                                         QStringLiteral("N"), QStringLiteral("10000"));
    const QCommandLineOption seedOption(QStringLiteral("seed"), QStringLiteral("Random seed (default 1)."),
                                        QStringLiteral("N"), QStringLiteral("1"));
    const QCommandLineOption jsonOption(QStringLiteral("json"),
                                        QStringLiteral("Also print the figures as one JSON object on the last line."));
    parser.addOptions({arrayOption, methodOption, noiseOption, countOption, seedOption, jsonOption});
    if (const std::optional<int> code = parseOptionsOnly(parser, arguments, kCommand))
        return *code;

    const Carrier carrier = *Carrier::forChannel(5);
    const QString arrayName = parser.value(arrayOption).trimmed();
    const std::optional<ArrayKind> arrayKind = builtInArrayKind(arrayName.toStdString());
    if (!arrayKind) {
        printError(kCommand, QStringLiteral("--array must be rta or orthogonal, got '%1'").arg(arrayName));
        return ExitUsageError;
    }
    const Result<ArrayGeometry> geometry = ArrayGeometry::builtIn(*arrayKind, carrier);

    AccuracyRequest request;
    const QString methodName = parser.value(methodOption).trimmed();
    if (methodName != QLatin1String("all")) {
        const std::optional<AccuracyMethod> method = accuracyMethodFromName(methodName.toStdString());
        if (!method) {
            printError(kCommand, QStringLiteral("--method must be paper, exact, ml or all, got '%1'").arg(methodName));
            return ExitUsageError;
        }
        request.methods = {*method};
    }

    const std::optional<double> noiseDeg = parseFiniteNumber(parser.value(noiseOption));
    if (!noiseDeg || *noiseDeg <= 0.0 || *noiseDeg > 180.0) {
        printError(kCommand, QStringLiteral("--noise-deg must be a number above 0 and at most 180, got '%1'")
                                 .arg(parser.value(noiseOption)));
        return ExitUsageError;
    }
    request.phaseNoiseRad = degToRad(*noiseDeg);

    bool countOk = false;
    const qulonglong count = parser.value(countOption).trimmed().toULongLong(&countOk);
    if (!countOk || count == 0 || count > kMaxDirections) {
        printError(kCommand, QStringLiteral("--n must be a whole number from 1 to %1, got '%2'")
                                 .arg(kMaxDirections)
                                 .arg(parser.value(countOption)));
        return ExitUsageError;
    }
    request.directions = static_cast<std::size_t>(count);

    bool seedOk = false;
    const qulonglong seed = parser.value(seedOption).trimmed().toULongLong(&seedOk);
    if (!seedOk) {
        printError(kCommand, QStringLiteral("--seed must be a whole number from 0 to 18446744073709551615, got '%1'")
                                 .arg(parser.value(seedOption)));
        return ExitUsageError;
    }
    request.seed = seed;

    const Result<std::vector<MethodAccuracy>> figures = computeAccuracy(*geometry, request);
    if (!figures) {
        printError(kCommand, QString::fromStdString(figures.error()));
        return ExitUsageError;
    }
    std::printf("accuracy: %s array, channel 5, %llu directions, %s deg phase noise per antenna, seed %llu\n",
                arrayName.toLocal8Bit().constData(), count, figure(*noiseDeg, 2).c_str(), seed);
    printTable(*figures);
    if (parser.isSet(jsonOption))
        std::printf("%s\n", accuracyJson(*figures).c_str());
    return ExitOk;
}

} // namespace reloki::cli
