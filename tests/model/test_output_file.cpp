// OutputFile: what the station writes never destroys what was there. Inputs
// are refused as outputs (through symlinks and hard links), devices and FIFOs
// are written into and stay what they are, a regular file appears whole or
// not at all, even when the disk fills during the last write.
#include "OutputFile.h"

#include <gtest/gtest.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <dirent.h>
#include <fcntl.h>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/mount.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/un.h>
#include <thread>
#include <unistd.h>
#include <vector>

using namespace reloki;

namespace {

class TempDir {
public:
    TempDir()
    {
        char pattern[] = "/tmp/reloki-output-XXXXXX";
        const char *made = ::mkdtemp(pattern);
        EXPECT_NE(made, nullptr);
        m_path = made ? made : "/tmp";
    }
    ~TempDir()
    {
        for (const std::string &name : entries())
            ::unlink((m_path + "/" + name).c_str());
        ::rmdir(m_path.c_str());
    }
    TempDir(const TempDir &) = delete;
    TempDir &operator=(const TempDir &) = delete;

    std::string file(const std::string &name) const { return m_path + "/" + name; }
    const std::string &path() const { return m_path; }
    /// Every name in the folder but . and ..
    std::vector<std::string> entries() const
    {
        std::vector<std::string> names;
        if (DIR *dir = ::opendir(m_path.c_str())) {
            while (const dirent *entry = ::readdir(dir)) {
                const std::string name = entry->d_name;
                if (name != "." && name != "..")
                    names.push_back(name);
            }
            ::closedir(dir);
        }
        return names;
    }

private:
    std::string m_path;
};

std::string contents(const std::string &path)
{
    std::ifstream in(path, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
}

void writeText(const std::string &path, const std::string &text) { std::ofstream(path, std::ios::binary) << text; }

mode_t modeOf(const std::string &path)
{
    struct stat st {};
    return ::lstat(path.c_str(), &st) == 0 ? st.st_mode : 0;
}

bool contains(const std::string &text, const std::string &part) { return text.find(part) != std::string::npos; }

} // namespace

TEST(OutputFile, ANewFileAppearsOnlyWhenCommittedAndLeavesNoTemporary)
{
    TempDir dir;
    const std::string out = dir.file("out.csv");
    Result<OutputFile> file = OutputFile::open(out);
    ASSERT_TRUE(file) << file.error();
    file.value().write("a,b\n");
    file.value().stream() << 1 << ',' << 2 << '\n';
    EXPECT_EQ(modeOf(out), 0u) << "nothing under the name before commit";
    ASSERT_FALSE(file.value().commit());
    EXPECT_EQ(contents(out), "a,b\n1,2\n");
    EXPECT_EQ(dir.entries(), std::vector<std::string>{"out.csv"});
    EXPECT_FALSE(file.value().isStream());
}

TEST(OutputFile, AnOutputNotCommittedLeavesTheOldFileAndNoTemporary)
{
    TempDir dir;
    const std::string out = dir.file("out.csv");
    writeText(out, "old\n");
    {
        Result<OutputFile> file = OutputFile::open(out);
        ASSERT_TRUE(file) << file.error();
        file.value().write(std::string(200'000, 'x'));
    }
    EXPECT_EQ(contents(out), "old\n");
    EXPECT_EQ(dir.entries(), std::vector<std::string>{"out.csv"});
}

TEST(OutputFile, AReplacedFileKeepsItsPermissionsAndASymlinkStaysALink)
{
    TempDir dir;
    const std::string target = dir.file("target.json");
    writeText(target, "old");
    ::chmod(target.c_str(), 0640);
    const std::string link = dir.file("link.json");
    ASSERT_EQ(::symlink(target.c_str(), link.c_str()), 0);

    ASSERT_FALSE(writeWholeFile(link, "new"));
    EXPECT_TRUE(S_ISLNK(modeOf(link)));
    EXPECT_EQ(contents(target), "new");
    EXPECT_EQ(modeOf(target) & 07777, 0640u);
}

TEST(OutputFile, AnInputIsRefusedThroughItsPathASymlinkAndAHardLink)
{
    TempDir dir;
    const std::string input = dir.file("session.db");
    writeText(input, "precious");
    const std::string hard = dir.file("hard.db");
    ASSERT_EQ(::link(input.c_str(), hard.c_str()), 0);
    const std::string soft = dir.file("soft.db");
    ASSERT_EQ(::symlink(input.c_str(), soft.c_str()), 0);
    OutputRules rules;
    rules.inputs = {input};
    for (const std::string &out : {input, hard, soft, dir.path() + "/./session.db"}) {
        Result<OutputFile> file = OutputFile::open(out, rules);
        ASSERT_FALSE(file) << out;
        EXPECT_TRUE(contains(file.error(), out)) << file.error();
        EXPECT_TRUE(contains(file.error(), "input")) << file.error();
        EXPECT_EQ(inputAt(out, rules), input);
        EXPECT_EQ(contents(input), "precious");
    }
    EXPECT_FALSE(inputAt(dir.file("other.csv"), rules));
}

// A recording closed cleanly has no -wal beside it: a CSV written there
// would be taken for its log by the next writer that opens it.
TEST(OutputFile, AnInputsCompanionNameIsRefusedWhereNoFileIsThereYet)
{
    TempDir dir;
    const std::string input = dir.file("session.db");
    writeText(input, "precious");
    OutputRules rules;
    rules.inputs = {input};
    rules.companions = {{input + "-wal", input}, {input + "-journal", input}};
    for (const std::string &out : {input + "-wal", dir.path() + "/./session.db-journal"}) {
        Result<OutputFile> file = OutputFile::open(out, rules);
        ASSERT_FALSE(file) << out;
        EXPECT_TRUE(contains(file.error(), "journal of the input " + input)) << file.error();
        EXPECT_EQ(inputAt(out, rules), input);
    }
    EXPECT_EQ(dir.entries(), std::vector<std::string>{"session.db"});
}

TEST(OutputFile, AnInputAddedBringsItsSqliteCompanions)
{
    OutputRules rules;
    rules.addInput("/data/session.db");
    EXPECT_EQ(rules.inputs, std::vector<std::string>{"/data/session.db"});
    const std::vector<std::pair<std::string, std::string>> companions{{"/data/session.db-wal", "/data/session.db"},
                                                                      {"/data/session.db-shm", "/data/session.db"},
                                                                      {"/data/session.db-journal", "/data/session.db"}};
    EXPECT_EQ(rules.companions, companions);
}

TEST(OutputFile, ACharacterDeviceIsWrittenIntoNeverReplaced)
{
    // /dev/null itself, and a node made like it where the test may.
    std::vector<std::string> nodes{"/dev/null"};
    TempDir dir;
    const std::string made = dir.file("null");
    if (::mknod(made.c_str(), S_IFCHR | 0666, makedev(1, 3)) == 0)
        nodes.push_back(made);
    for (const std::string &node : nodes) {
        Result<OutputFile> file = OutputFile::open(node);
        ASSERT_TRUE(file) << file.error();
        EXPECT_TRUE(file.value().isStream());
        file.value().write("rows\n");
        ASSERT_FALSE(file.value().commit());
        EXPECT_TRUE(S_ISCHR(modeOf(node))) << node << " is still a character device";
    }
}

TEST(OutputFile, AFullDeviceIsAnErrorNamingTheCause)
{
    if (::access("/dev/full", W_OK) != 0)
        GTEST_SKIP() << "no writable /dev/full";
    Result<OutputFile> file = OutputFile::open("/dev/full");
    ASSERT_TRUE(file) << file.error();
    file.value().write(std::string(100'000, 'x'));
    const std::optional<Error> error = file.value().commit();
    ASSERT_TRUE(error);
    EXPECT_TRUE(contains(error->message, "/dev/full")) << error->message;
    EXPECT_TRUE(contains(error->message, "the disk is full")) << error->message;
}

TEST(OutputFile, AFifoIsWrittenInto)
{
    TempDir dir;
    const std::string fifo = dir.file("pipe");
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    std::string received;
    std::thread reader([&] { received = contents(fifo); });
    {
        Result<OutputFile> file = OutputFile::open(fifo);
        ASSERT_TRUE(file) << file.error();
        file.value().write("through the pipe\n");
        EXPECT_FALSE(file.value().commit());
    }
    reader.join();
    EXPECT_EQ(received, "through the pipe\n");
    EXPECT_TRUE(S_ISFIFO(modeOf(fifo)));
}

TEST(OutputFile, AFolderASocketAndABlockDeviceAreRefused)
{
    TempDir dir;
    std::vector<std::string> refused{dir.path()};
    const std::string socketPath = dir.file("sock");
    const int fd = ::socket(AF_UNIX, SOCK_STREAM, 0);
    sockaddr_un address{};
    address.sun_family = AF_UNIX;
    std::snprintf(address.sun_path, sizeof address.sun_path, "%s", socketPath.c_str());
    if (fd >= 0 && ::bind(fd, reinterpret_cast<const sockaddr *>(&address), sizeof address) == 0)
        refused.push_back(socketPath);
    const std::string block = dir.file("disk");
    if (::mknod(block.c_str(), S_IFBLK | 0600, makedev(7, 200)) == 0)
        refused.push_back(block);
    for (const std::string &path : refused) {
        const mode_t before = modeOf(path);
        Result<OutputFile> file = OutputFile::open(path);
        ASSERT_FALSE(file) << path;
        EXPECT_TRUE(contains(file.error(), path)) << file.error();
        EXPECT_TRUE(contains(file.error(), "not a file")) << file.error();
        EXPECT_EQ(modeOf(path), before);
    }
    if (fd >= 0)
        ::close(fd);
}

TEST(OutputFile, AnExistingFileNeedsForceWhereTheCommandSaysSo)
{
    TempDir dir;
    const std::string out = dir.file("table.json");
    writeText(out, "kept");
    OutputRules rules;
    rules.replaceExisting = false;
    Result<OutputFile> file = OutputFile::open(out, rules);
    ASSERT_FALSE(file);
    EXPECT_TRUE(contains(file.error(), "exists (--force replaces it)")) << file.error();
    EXPECT_EQ(contents(out), "kept");
}

TEST(OutputFile, AMissingFolderIsNamed)
{
    Result<OutputFile> file = OutputFile::open("/nonexistent-folder/out.csv");
    ASSERT_FALSE(file);
    EXPECT_TRUE(contains(file.error(), "cannot create /nonexistent-folder/out.csv")) << file.error();
    EXPECT_TRUE(contains(file.error(), "does not exist")) << file.error();
}

TEST(OutputFile, DashIsStandardOutputOnlyWhereAllowed)
{
    OutputRules rules;
    rules.dashIsStdout = true;
    Result<OutputFile> out = OutputFile::open("-", rules);
    ASSERT_TRUE(out) << out.error();
    EXPECT_TRUE(out.value().toStdout());
    EXPECT_FALSE(out.value().commit());
}

// A small file system filled while the last bytes are written: the file
// that was there stays, no temporary is left, and the cause is named.
TEST(OutputFile, ADiskFullDuringTheLastWriteLeavesTheOldFileAndNoTemporary)
{
    TempDir dir;
    if (::mount("tmpfs", dir.path().c_str(), "tmpfs", 0, "size=64k") != 0)
        GTEST_SKIP() << "mounting a tmpfs needs root: " << std::strerror(errno);
    struct Unmount {
        const std::string &path;
        ~Unmount() { ::umount(path.c_str()); }
    } unmount{dir.path()};
    const std::string out = dir.file("export.csv");
    writeText(out, "the previous export\n");
    Result<OutputFile> file = OutputFile::open(out);
    ASSERT_TRUE(file) << file.error();
    file.value().write(std::string(40'000, 'a'));
    file.value().write(std::string(40'000, 'b')); // more than the disk holds
    const std::optional<Error> error = file.value().commit();
    ASSERT_TRUE(error);
    EXPECT_TRUE(contains(error->message, out)) << error->message;
    EXPECT_TRUE(contains(error->message, "the disk is full")) << error->message;
    EXPECT_EQ(contents(out), "the previous export\n");
    EXPECT_EQ(dir.entries(), std::vector<std::string>{"export.csv"});
}

TEST(OutputFile, WriteErrorsAreSaidInAUsersWords)
{
    EXPECT_EQ(describeWriteErrno(ENOSPC), "the disk is full");
    EXPECT_EQ(describeWriteErrno(EROFS), "the file system is read-only");
    EXPECT_EQ(describeWriteErrno(EACCES), "permission denied");
}
