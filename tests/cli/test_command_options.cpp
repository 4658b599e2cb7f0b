// The command line's option table (app/CommandOptions.h): how every
// command declares its options and reads them into its settings.

#include "CommandOptions.h"

#include <gtest/gtest.h>

#include <QStringList>

namespace reloki::cli {
namespace {

struct Settings {
    bool fast = false;
    QString name;
    double seconds = 0.0;
    QStringList order; ///< the rows that read, in turn
};

CommandOptions<Settings> table()
{
    const QCommandLineOption fast = makeOption("fast", QStringLiteral("Go fast."));
    const QCommandLineOption name = makeOption("name", QStringLiteral("A name."), "NAME", QStringLiteral("anna"));
    const QCommandLineOption seconds = makeOption("seconds", QStringLiteral("How long."), "S", QStringLiteral("1"));
    CommandOptions<Settings> options(QStringLiteral("demo"), QStringLiteral("A command for the test."));
    options.add(fast, readFlag(fast, &Settings::fast));
    options.add(name, [name](const QCommandLineParser &parser, Settings &settings) -> OptionCheck {
        settings.order.append(QStringLiteral("name"));
        settings.name = parser.value(name);
        if (settings.name == QLatin1String("bad"))
            return OptionRefusal{QStringLiteral("--name is bad data"), ExitDataError};
        return std::nullopt;
    });
    options.add(seconds, readNumber<Settings>(seconds, true, [](Settings &s) -> double & { return s.seconds; }));
    options.check([](const QCommandLineParser &, Settings &settings) -> OptionCheck {
        settings.order.append(QStringLiteral("check"));
        if (settings.fast && settings.seconds > 10.0)
            return refuse(QStringLiteral("--fast runs 10 s at most"));
        return std::nullopt;
    });
    return options;
}

std::optional<int> parse(const QStringList &arguments, Settings &settings, std::string *err = nullptr)
{
    testing::internal::CaptureStderr();
    const std::optional<int> code = table().parse(QStringList{QStringLiteral("reloki")} + arguments, settings);
    const std::string text = testing::internal::GetCapturedStderr();
    if (err)
        *err = text;
    return code;
}

TEST(CommandOptions, ReadsEveryRowIntoTheSettingsInTurn)
{
    Settings settings;
    EXPECT_EQ(parse({QStringLiteral("--fast"), QStringLiteral("--seconds"), QStringLiteral("2.5")}, settings),
              std::nullopt);
    EXPECT_TRUE(settings.fast);
    EXPECT_EQ(settings.name, QStringLiteral("anna")); // the default
    EXPECT_DOUBLE_EQ(settings.seconds, 2.5);
    EXPECT_EQ(settings.order, (QStringList{QStringLiteral("name"), QStringLiteral("check")}));
}

TEST(CommandOptions, TheFirstRefusalIsReportedWithItsExitStatus)
{
    Settings settings;
    std::string err;
    EXPECT_EQ(parse({QStringLiteral("--seconds"), QStringLiteral("0")}, settings, &err), ExitUsageError);
    EXPECT_EQ(err, "reloki demo: --seconds must be a positive number, got '0'\n");
    EXPECT_EQ(parse({QStringLiteral("--name"), QStringLiteral("bad"), QStringLiteral("--seconds"), QStringLiteral("0")},
                    settings, &err),
              ExitDataError);
    EXPECT_EQ(err, "reloki demo: --name is bad data\n");
    EXPECT_EQ(parse({QStringLiteral("--fast"), QStringLiteral("--seconds"), QStringLiteral("11")}, settings, &err),
              ExitUsageError);
    EXPECT_EQ(err, "reloki demo: --fast runs 10 s at most\n");
}

TEST(CommandOptions, RefusesArgumentsAndUnknownOptionsAndPrintsHelp)
{
    Settings settings;
    std::string err;
    EXPECT_EQ(parse({QStringLiteral("extra")}, settings, &err), ExitUsageError);
    EXPECT_EQ(err, "reloki demo: unexpected argument 'extra'\n");
    EXPECT_EQ(parse({QStringLiteral("--slow")}, settings, &err), ExitUsageError);
    EXPECT_EQ(err, "reloki demo: Unknown option 'slow'.\n");
    testing::internal::CaptureStdout();
    EXPECT_EQ(parse({QStringLiteral("--help")}, settings), ExitOk);
    const std::string help = testing::internal::GetCapturedStdout();
    EXPECT_EQ(help.rfind("Usage: reloki demo [options]\n", 0), 0U) << help;
    EXPECT_NE(help.find("--name <NAME>"), std::string::npos) << help;
    EXPECT_TRUE(settings.order.isEmpty()); // nothing read after help or a refusal of the parse
}

TEST(CommandOptions, RunsTheCommandWithItsSettingsOrEndsWithTheParsesCode)
{
    bool ran = false;
    const auto run = [&ran](const Settings &settings) {
        ran = true;
        return settings.fast ? 7 : 8;
    };
    EXPECT_EQ(table().run({QStringLiteral("reloki"), QStringLiteral("--fast")}, run), 7);
    EXPECT_TRUE(ran);
    ran = false;
    testing::internal::CaptureStderr();
    EXPECT_EQ(table().run({QStringLiteral("reloki"), QStringLiteral("--seconds=x")}, run), ExitUsageError);
    testing::internal::GetCapturedStderr();
    EXPECT_FALSE(ran);
}

TEST(CommandOptions, ACommandWithAnArgumentShowsItAndAChecksReadsIt)
{
    CommandOptions<Settings> options(QStringLiteral("demo"), QStringLiteral("A command for the test."));
    options.argument(QStringLiteral("FILE.db"), QStringLiteral("The recording."));
    options.check([](const QCommandLineParser &parser, Settings &settings) -> OptionCheck {
        if (parser.positionalArguments().size() != 1)
            return refuse(QStringLiteral("one FILE.db"));
        settings.name = parser.positionalArguments().first();
        return std::nullopt;
    });
    Settings settings;
    EXPECT_EQ(options.parse({QStringLiteral("reloki"), QStringLiteral("a.db")}, settings), std::nullopt);
    EXPECT_EQ(settings.name, QStringLiteral("a.db"));
    testing::internal::CaptureStderr();
    EXPECT_EQ(options.parse({QStringLiteral("reloki")}, settings), ExitUsageError);
    EXPECT_EQ(testing::internal::GetCapturedStderr(), "reloki demo: one FILE.db\n");
    testing::internal::CaptureStdout();
    EXPECT_EQ(options.parse({QStringLiteral("reloki"), QStringLiteral("--help")}, settings), ExitOk);
    const std::string help = testing::internal::GetCapturedStdout();
    EXPECT_NE(help.find("Arguments:\n  FILE.db"), std::string::npos) << help;
}

TEST(CommandOptions, SharedOptionsAreDeclaredOnce)
{
    const QCommandLineOption port = boardPortOption();
    EXPECT_EQ(port.names(), QStringList{QStringLiteral("port")});
    EXPECT_EQ(port.valueName(), QStringLiteral("PORT"));
    QCommandLineParser parser;
    parser.addOption(port);
    ASSERT_TRUE(parser.parse({QStringLiteral("reloki")}));
    const OptionCheck missing = requirePort(parser, port);
    ASSERT_TRUE(missing);
    EXPECT_EQ(missing->message, QStringLiteral("--port PORT is required"));
    EXPECT_EQ(missing->code, ExitUsageError);
    EXPECT_TRUE(jsonOption(QStringLiteral("JSON.")).valueName().isEmpty());
}

} // namespace
} // namespace reloki::cli
