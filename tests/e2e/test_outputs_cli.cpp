// What the `reloki` commands write never destroys data, run as a user runs
// them (as root, as on a field laptop): an output that is one of the inputs
// (by name, hard link or symlink) is refused and the input kept byte for
// byte; a device node is written into and stays a device; a folder is
// refused; a disk that fills during the last write leaves no partial and no
// temporary file, and the error names the file and the cause.
#include "RelokiRun.h"
#include "SessionFixture.h"

#include <QCryptographicHash>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QTemporaryDir>

#include <gtest/gtest.h>

#include <sys/mount.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

using namespace reloki;
using namespace reloki::test;

namespace {

constexpr int kTimeoutMs = 240'000;

QByteArray digest(const QString &path)
{
    QFile file(path);
    if (!file.open(QIODevice::ReadOnly))
        return {};
    return QCryptographicHash::hash(file.readAll(), QCryptographicHash::Sha256);
}

bool isCharacterDevice(const QString &path)
{
    struct stat st {};
    return ::lstat(path.toLocal8Bit().constData(), &st) == 0 && S_ISCHR(st.st_mode);
}

// One recording and one sweep, made once for every test.
struct Inputs {
    QTemporaryDir dir;
    QString recording = dir.filePath(QStringLiteral("session.db"));
    QString sweep = dir.filePath(QStringLiteral("sweep.db"));
    QString csv = dir.filePath(QStringLiteral("rows.csv"));
    QString file(const char *name) const { return dir.filePath(QString::fromLatin1(name)); }
};

const Inputs &inputs()
{
    static Inputs made;
    static const bool ready = [] {
        SessionFixtureOptions options;
        options.durationS = 4.0;
        EXPECT_EQ(writeSessionFixture(made.recording, options), "");
        const CliRun sweep = runReloki({QStringLiteral("sweep"), QStringLiteral("--simulate"), QStringLiteral("--grid"),
                                        QStringLiteral("coarse"), QStringLiteral("--readings"), QStringLiteral("3"),
                                        QStringLiteral("--output"), made.sweep},
                                       kTimeoutMs);
        EXPECT_EQ(sweep.exitCode, 0) << describe(sweep);
        QFile csv(made.csv);
        EXPECT_TRUE(csv.open(QIODevice::WriteOnly));
        csv.write("range_m,phi1_deg,phi2_deg,phi3_deg,phi4_deg\n3,10,20,30,40\n2,0,5,10,15\n");
        return true;
    }();
    (void)ready;
    return made;
}

// Every command that writes an output, pointed at `out`.
std::vector<QStringList> commandsWriting(const QString &out)
{
    const Inputs &in = inputs();
    return {
        {QStringLiteral("export"), in.recording, QStringLiteral("--csv"), out},
        {QStringLiteral("export"), in.recording, QStringLiteral("--csv"), out, QStringLiteral("--what"),
         QStringLiteral("measurements")},
        {QStringLiteral("export"), in.recording, QStringLiteral("--mcap"), out},
        {QStringLiteral("replay"), in.recording, QStringLiteral("--max"), QStringLiteral("--csv"), out},
        {QStringLiteral("covmap"), in.sweep, QStringLiteral("--csv"), out},
        {QStringLiteral("covmap-compare"), in.sweep, in.sweep, QStringLiteral("--csv"), out},
        {QStringLiteral("correction"), QStringLiteral("learn"), in.sweep, QStringLiteral("--output"), out,
         QStringLiteral("--force")},
        {QStringLiteral("estimate"), QStringLiteral("--input"), in.csv, QStringLiteral("--output"), out},
    };
}

std::string what(const QStringList &arguments, const CliRun &run)
{
    return arguments.join(QLatin1Char(' ')).toStdString() + "\n" + describe(run);
}

} // namespace

TEST(OutputsCli, AnOutputThatIsAnInputIsRefusedAndTheInputKept)
{
    const Inputs &in = inputs();
    const QString hardLink = in.file("hard-link.db");
    const QString symlink = in.file("symlink.db");
    ASSERT_EQ(::link(in.recording.toLocal8Bit().constData(), hardLink.toLocal8Bit().constData()), 0);
    ASSERT_TRUE(QFile::link(in.recording, symlink));
    const QString sweepLink = in.file("sweep-link.db");
    ASSERT_TRUE(QFile::link(in.sweep, sweepLink));

    const std::vector<QStringList> cases{
        {QStringLiteral("export"), in.recording, QStringLiteral("--csv"), in.recording},
        {QStringLiteral("export"), in.recording, QStringLiteral("--csv"), hardLink},
        {QStringLiteral("export"), in.recording, QStringLiteral("--csv"), symlink},
        {QStringLiteral("export"), in.recording, QStringLiteral("--csv"), in.recording + QStringLiteral("-wal")},
        {QStringLiteral("export"), in.recording, QStringLiteral("--mcap"), in.recording},
        {QStringLiteral("export"), in.recording, QStringLiteral("--mcap"), hardLink},
        {QStringLiteral("replay"), in.recording, QStringLiteral("--max"), QStringLiteral("--csv"), in.recording},
        {QStringLiteral("replay"), in.recording, QStringLiteral("--max"), QStringLiteral("--csv"), symlink},
        {QStringLiteral("covmap"), in.sweep, QStringLiteral("--csv"), in.sweep},
        {QStringLiteral("covmap"), in.sweep, QStringLiteral("--csv"), sweepLink},
        {QStringLiteral("covmap-compare"), in.recording, in.sweep, QStringLiteral("--csv"), in.sweep},
        {QStringLiteral("correction"), QStringLiteral("learn"), in.sweep, QStringLiteral("--output"), in.sweep,
         QStringLiteral("--force")},
        {QStringLiteral("estimate"), QStringLiteral("--input"), in.csv, QStringLiteral("--output"), in.csv},
    };
    const QByteArray recording = digest(in.recording);
    const QByteArray sweep = digest(in.sweep);
    const QByteArray csv = digest(in.csv);
    for (const QStringList &arguments : cases) {
        const CliRun run = runReloki(arguments, kTimeoutMs);
        EXPECT_EQ(run.exitCode, 1) << what(arguments, run);
        EXPECT_TRUE(run.err.contains(QStringLiteral("input"))) << what(arguments, run);
        EXPECT_TRUE(run.err.contains(QStringLiteral("nothing was written"))) << what(arguments, run);
        EXPECT_EQ(digest(in.recording), recording) << what(arguments, run);
        EXPECT_EQ(digest(in.sweep), sweep) << what(arguments, run);
        EXPECT_EQ(digest(in.csv), csv) << what(arguments, run);
        // The fixture's log is empty or absent (readers may make an empty one); never a CSV.
        EXPECT_EQ(QFileInfo(in.recording + QStringLiteral("-wal")).size(), 0) << what(arguments, run);
    }
    // The recording still opens.
    const CliRun info = runReloki({QStringLiteral("info"), in.recording}, kTimeoutMs);
    EXPECT_EQ(info.exitCode, 0) << describe(info);
    QFile::remove(hardLink);
    QFile::remove(symlink);
    QFile::remove(sweepLink);
}

TEST(OutputsCli, ADeviceNodeIsWrittenIntoAndStaysADevice)
{
    const Inputs &in = inputs();
    QStringList nodes{QStringLiteral("/dev/null")};
    const QString made = in.file("null-node");
    if (::mknod(made.toLocal8Bit().constData(), S_IFCHR | 0666, makedev(1, 3)) == 0)
        nodes.append(made);
    for (const QString &node : nodes) {
        for (const QStringList &arguments : commandsWriting(node)) {
            const CliRun run = runReloki(arguments, kTimeoutMs);
            EXPECT_EQ(run.exitCode, 0) << what(arguments, run);
            EXPECT_TRUE(isCharacterDevice(node)) << what(arguments, run);
        }
    }
    QFile::remove(made);

    // /dev/stdout as every Unix tool takes it.
    const CliRun toStdout = runReloki(
        {QStringLiteral("export"), in.recording, QStringLiteral("--csv"), QStringLiteral("/dev/stdout")}, kTimeoutMs);
    EXPECT_EQ(toStdout.exitCode, 0) << describe(toStdout);
    EXPECT_TRUE(toStdout.out.startsWith(QStringLiteral("host_time_s,"))) << describe(toStdout);
}

TEST(OutputsCli, AFolderIsRefusedAsAnOutput)
{
    const Inputs &in = inputs();
    const QString folder = in.file("a-folder");
    ASSERT_TRUE(QDir().mkpath(folder));
    for (const QStringList &arguments : commandsWriting(folder)) {
        const CliRun run = runReloki(arguments, kTimeoutMs);
        EXPECT_EQ(run.exitCode, 2) << what(arguments, run);
        EXPECT_TRUE(run.err.contains(QStringLiteral("is a folder"))) << what(arguments, run);
        EXPECT_TRUE(QFileInfo(folder).isDir()) << what(arguments, run);
    }
}

// A small tmpfs filled but for a few kilobytes: every output is larger, so
// the disk fills during its last writes.
TEST(OutputsCli, ADiskFullDuringTheWriteLeavesNoPartialFileAndSaysSo)
{
    const Inputs &in = inputs();
    QTemporaryDir disk;
    ASSERT_TRUE(disk.isValid());
    if (::mount("tmpfs", disk.path().toLocal8Bit().constData(), "tmpfs", 0, "size=256k") != 0)
        GTEST_SKIP() << "mounting a tmpfs needs root";
    struct Unmount {
        QString path;
        ~Unmount() { ::umount(path.toLocal8Bit().constData()); }
    } unmount{disk.path()};
    {
        QFile filler(disk.filePath(QStringLiteral("filler")));
        ASSERT_TRUE(filler.open(QIODevice::WriteOnly));
        filler.write(QByteArray(256 * 1024 - 4096, 'f'));
    }
    const QString out = disk.filePath(QStringLiteral("out.csv"));
    for (const QStringList &arguments : commandsWriting(out)) {
        if (arguments.contains(QStringLiteral("estimate")))
            continue; // its output is a few hundred bytes: it fits
        const CliRun run = runReloki(arguments, kTimeoutMs);
        EXPECT_EQ(run.exitCode, 1) << what(arguments, run);
        EXPECT_TRUE(run.err.contains(out)) << what(arguments, run);
        EXPECT_TRUE(run.err.contains(QStringLiteral("the disk is full"))) << what(arguments, run);
        EXPECT_FALSE(QFileInfo::exists(out)) << what(arguments, run);
        EXPECT_EQ(QDir(disk.path()).entryList(QDir::AllEntries | QDir::Hidden | QDir::NoDotAndDotDot),
                  QStringList{QStringLiteral("filler")})
            << what(arguments, run);
    }

    // A file that was there stays as it was.
    {
        QFile filler(disk.filePath(QStringLiteral("filler")));
        ASSERT_TRUE(filler.resize(256 * 1024 - 8192));
    }
    {
        QFile previous(out);
        ASSERT_TRUE(previous.open(QIODevice::WriteOnly));
        previous.write("the previous export\n");
    }
    const QStringList arguments{QStringLiteral("export"), in.recording, QStringLiteral("--csv"), out};
    const CliRun run = runReloki(arguments, kTimeoutMs);
    EXPECT_EQ(run.exitCode, 1) << what(arguments, run);
    EXPECT_TRUE(run.err.contains(QStringLiteral("it is unchanged"))) << what(arguments, run);
    QFile previous(out);
    ASSERT_TRUE(previous.open(QIODevice::ReadOnly));
    EXPECT_EQ(previous.readAll(), QByteArray("the previous export\n"));
}
