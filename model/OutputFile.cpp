#include "OutputFile.h"

#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <random>
#include <streambuf>
#include <sys/stat.h>
#include <unistd.h>

namespace reloki {

namespace {

constexpr std::size_t kBufferBytes = 64 * 1024;

std::string folderOf(const std::string &path)
{
    const std::size_t slash = path.find_last_of('/');
    if (slash == std::string::npos)
        return ".";
    return slash == 0 ? "/" : path.substr(0, slash);
}

std::string nameOf(const std::string &path)
{
    const std::size_t slash = path.find_last_of('/');
    return slash == std::string::npos ? path : path.substr(slash + 1);
}

// What kind of thing a non-regular file is, for a refusal.
const char *kindOf(mode_t mode)
{
    if (S_ISDIR(mode))
        return "a folder";
    if (S_ISBLK(mode))
        return "a block device";
    if (S_ISSOCK(mode))
        return "a socket";
    if (S_ISCHR(mode))
        return "a character device";
    if (S_ISFIFO(mode))
        return "a FIFO (named pipe)";
    return "a special file";
}

bool writesInto(mode_t mode) { return S_ISCHR(mode) || S_ISFIFO(mode); }

// The input `target` is, if any: same device and inode.
std::optional<std::string> inputMatching(const struct stat &target, const std::vector<std::string> &inputs)
{
    for (const std::string &input : inputs) {
        struct stat in {};
        if (!input.empty() && ::stat(input.c_str(), &in) == 0 && in.st_dev == target.st_dev &&
            in.st_ino == target.st_ino)
            return input;
    }
    return std::nullopt;
}

// `path` with its folder resolved (symlinks, "..", "."), so that two
// spellings of one name compare equal whether or not the file exists.
std::string absoluteName(const std::string &path)
{
    char folder[PATH_MAX];
    if (!::realpath(folderOf(path).c_str(), folder))
        return path;
    return std::string(folder) + "/" + nameOf(path);
}

Error sameAsInput(const std::string &path, const std::string &input)
{
    if (path == input)
        return Error{path + " is the command's input: choose another output file; nothing was written"};
    return Error{path + " is the same file as the input " + input +
                 ": choose another output file; nothing was written"};
}

bool writeAll(int fd, const char *data, std::size_t size, int &error)
{
    while (size > 0) {
        const ssize_t written = ::write(fd, data, size);
        if (written < 0) {
            if (errno == EINTR)
                continue;
            error = errno;
            return false;
        }
        data += written;
        size -= static_cast<std::size_t>(written);
    }
    return true;
}

// A temporary file in `folder` that names its target, created exclusively
// with the mode a new file gets (0666 less the umask).
int createTemporary(const std::string &folder, const std::string &name, std::string &temporary, int &error)
{
    std::random_device random;
    for (int attempt = 0; attempt < 100; ++attempt) {
        temporary = folder + "/." + name + ".partial-" + std::to_string(random() % 1000000u);
        const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
        if (fd >= 0)
            return fd;
        if (errno != EEXIST) {
            error = errno;
            return -1;
        }
    }
    error = EEXIST;
    return -1;
}

} // namespace

std::optional<std::string> nonRegularFileKind(const std::string &path)
{
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0 || S_ISREG(st.st_mode))
        return std::nullopt;
    return kindOf(st.st_mode);
}

std::optional<std::string> inputAt(const std::string &path, const OutputRules &rules)
{
    struct stat st {};
    if (!path.empty() && ::stat(path.c_str(), &st) == 0)
        if (std::optional<std::string> input = inputMatching(st, rules.inputs))
            return input;
    const std::string where = absoluteName(path);
    for (const auto &[name, input] : rules.companions)
        if (absoluteName(name) == where)
            return input;
    return std::nullopt;
}

void OutputRules::addInput(const std::string &path)
{
    inputs.push_back(path);
    for (const char *companion : {"-wal", "-shm", "-journal"})
        companions.emplace_back(path + companion, path);
}

std::string describeWriteErrno(int error)
{
    switch (error) {
    case ENOSPC:
        return "the disk is full";
    case EDQUOT:
        return "the disk quota is used up";
    case EROFS:
        return "the file system is read-only";
    case EACCES:
    case EPERM:
        return "permission denied";
    case EFBIG:
        return "the file is too large for its file system";
    case EIO:
        return "an input/output error (the disk or the device failed)";
    case ENOENT:
        return "its folder does not exist";
    case ENOTDIR:
        return "a part of its path is not a folder";
    case EPIPE:
        return "the reader went away (broken pipe)";
    default:
        return std::strerror(error);
    }
}

struct OutputFile::State : std::streambuf {
    std::string path;      ///< as given
    std::string target;    ///< the file put in place (symlinks resolved)
    std::string temporary; ///< empty: writing into `fd` directly
    int fd = -1;
    bool ownsFd = false;
    bool toStdout = false;
    bool direct = false; ///< standard output, a device or a FIFO
    bool isNew = true;   ///< no file was there before
    int error = 0;       ///< the first write error's errno
    std::string buffer;
    std::ostream out{this};

    State() { buffer.reserve(kBufferBytes); }
    State(const State &) = delete;
    State &operator=(const State &) = delete;
    ~State() override { discard(); }

    void append(const char *data, std::size_t size)
    {
        if (error)
            return;
        if (buffer.size() + size > kBufferBytes)
            drain();
        if (size >= kBufferBytes) {
            if (!error)
                writeAll(fd, data, size, error);
            return;
        }
        buffer.append(data, size);
    }

    void drain()
    {
        if (!error && !buffer.empty())
            writeAll(fd, buffer.data(), buffer.size(), error);
        buffer.clear();
    }

    void discard()
    {
        if (ownsFd && fd >= 0)
            ::close(fd);
        fd = -1;
        if (!temporary.empty())
            ::unlink(temporary.c_str());
        temporary.clear();
    }

    Error failure(int cause) const
    {
        const std::string kept = direct ? "" : isNew ? "; nothing was written" : "; it is unchanged";
        return Error{"cannot write " + path + ": " + describeWriteErrno(cause) + kept};
    }

    // std::streambuf: every character goes to append().
    int_type overflow(int_type c) override
    {
        if (c != traits_type::eof()) {
            const char ch = traits_type::to_char_type(c);
            append(&ch, 1);
        }
        return traits_type::not_eof(c);
    }
    std::streamsize xsputn(const char *data, std::streamsize size) override
    {
        append(data, static_cast<std::size_t>(size));
        return size;
    }
};

std::optional<Error> checkOutputPath(const std::string &path, const OutputRules &rules)
{
    if (path.empty())
        return Error{"no output file name was given"};
    if (path == "-" && rules.dashIsStdout) {
        struct stat out {};
        if (::fstat(STDOUT_FILENO, &out) == 0 && S_ISREG(out.st_mode))
            if (const std::optional<std::string> input = inputMatching(out, rules.inputs))
                return Error{"standard output is the input " + *input + ": nothing was written"};
        return std::nullopt;
    }
    const std::string where = absoluteName(path);
    for (const auto &[name, input] : rules.companions)
        if (absoluteName(name) == where)
            return Error{path + " is where SQLite keeps the journal of the input " + input +
                         ": choose another output file; nothing was written"};
    struct stat st {};
    if (::stat(path.c_str(), &st) == 0) {
        if (const std::optional<std::string> input = inputMatching(st, rules.inputs))
            return sameAsInput(path, *input);
        if (writesInto(st.st_mode))
            return std::nullopt;
        if (!S_ISREG(st.st_mode))
            return Error{path + " is " + kindOf(st.st_mode) + ", not a file: choose a file name; nothing was written"};
        if (!rules.replaceExisting)
            return Error{path + " exists (" + rules.existsHint + ")"};
        return std::nullopt;
    }
    if (errno != ENOENT)
        return Error{"cannot write " + path + ": " + describeWriteErrno(errno)};
    struct stat link {};
    if (::lstat(path.c_str(), &link) == 0)
        return Error{path + " is a symbolic link to a file that does not exist: nothing was written"};
    const std::string folder = folderOf(path);
    struct stat dir {};
    if (::stat(folder.c_str(), &dir) != 0 || !S_ISDIR(dir.st_mode))
        return Error{"cannot create " + path + ": the folder " + folder + " does not exist"};
    return std::nullopt;
}

Result<OutputFile> OutputFile::open(const std::string &path, const OutputRules &rules)
{
    if (std::optional<Error> refusal = checkOutputPath(path, rules))
        return *refusal;
    auto state = std::make_unique<State>();
    state->path = path;
    if (path == "-" && rules.dashIsStdout) {
        std::fflush(stdout); // what stdio holds goes first
        state->fd = STDOUT_FILENO;
        state->toStdout = true;
        state->direct = true;
        return OutputFile(std::move(state));
    }
    struct stat st {};
    const bool exists = ::stat(path.c_str(), &st) == 0;
    if (exists && writesInto(st.st_mode)) {
        // No O_TRUNC, no O_CREAT: what the user named is written into.
        const int fd = ::open(path.c_str(), O_WRONLY | O_NOCTTY | O_CLOEXEC);
        if (fd < 0)
            return Error{"cannot write " + path + ": " + describeWriteErrno(errno)};
        state->fd = fd;
        state->ownsFd = true;
        state->direct = true;
        return OutputFile(std::move(state));
    }
    // A symlink stays a symlink: the file it names is the one replaced.
    state->target = path;
    if (exists) {
        char resolved[PATH_MAX];
        if (::realpath(path.c_str(), resolved))
            state->target = resolved;
    }
    int error = 0;
    const int fd = createTemporary(folderOf(state->target), nameOf(state->target), state->temporary, error);
    if (fd < 0)
        return Error{"cannot create " + path + ": " + describeWriteErrno(error)};
    state->fd = fd;
    state->ownsFd = true;
    state->isNew = !exists;
    if (exists)
        ::fchmod(fd, st.st_mode & 07777); // a replaced file keeps its permissions
    return OutputFile(std::move(state));
}

OutputFile::OutputFile(std::unique_ptr<State> state) : m_state(std::move(state)) {}
OutputFile::OutputFile(OutputFile &&other) noexcept = default;
OutputFile &OutputFile::operator=(OutputFile &&other) noexcept = default;
OutputFile::~OutputFile() = default;

void OutputFile::write(std::string_view bytes) { m_state->append(bytes.data(), bytes.size()); }

std::ostream &OutputFile::stream() { return m_state->out; }

std::optional<Error> OutputFile::commit()
{
    State &s = *m_state;
    s.drain();
    if (s.direct) {
        if (s.ownsFd && s.fd >= 0 && ::close(s.fd) != 0 && s.error == 0)
            s.error = errno;
        s.fd = -1;
        if (s.error)
            return Error{"cannot write " + s.path + ": " + describeWriteErrno(s.error)};
        return std::nullopt;
    }
    // The data must be on the disk before the name points at it, or a
    // power cut could leave an empty file under the old name.
    if (!s.error && ::fsync(s.fd) != 0 && errno != EINVAL)
        s.error = errno;
    const int closed = ::close(s.fd);
    s.fd = -1;
    if (!s.error && closed != 0)
        s.error = errno;
    if (!s.error && ::rename(s.temporary.c_str(), s.target.c_str()) != 0)
        s.error = errno;
    if (s.error) {
        Error failure = s.failure(s.error);
        s.discard();
        return failure;
    }
    s.temporary.clear();
    // The rename itself is made durable by syncing the folder.
    const int dir = ::open(folderOf(s.target).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dir >= 0) {
        ::fsync(dir);
        ::close(dir);
    }
    return std::nullopt;
}

const std::string &OutputFile::path() const { return m_state->path; }

bool OutputFile::isStream() const { return m_state->direct; }

bool OutputFile::toStdout() const { return m_state->toStdout; }

std::optional<Error> writeWholeFile(const std::string &path, std::string_view bytes, const OutputRules &rules)
{
    Result<OutputFile> file = OutputFile::open(path, rules);
    if (!file)
        return Error{file.error()};
    file.value().write(bytes);
    return file.value().commit();
}

} // namespace reloki
