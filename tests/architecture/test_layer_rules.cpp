// The layer rules of docs/architecture.md, checked on the sources: every
// #include of the product resolved to the folder it names, and each edge
// held against the doc's own layer table, so the doc and the tree cannot
// disagree. Also the size bound on a product source file.

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

const fs::path kSourceDir = RELOKI_SOURCE_DIR;
// The product's top folders; sub-folders belong to the longest row naming them.
const std::vector<std::string> kProductFolders = {"model",   "device", "services",      "bridge",       "scene3d",
                                                  "widgets", "app",    "bench/measure", "bench/window", "firmware"};
constexpr int kMaxLines = 800;

/// One row of the doc's layer table.
struct Layer {
    std::string folder;            // "device/sim"
    std::set<std::string> folders; // the folders it may include, itself and below
    bool qt = false;
    bool vtk = false;
    /// When the row names system headers (firmware/): the only ones allowed.
    std::optional<std::set<std::string>> systemHeaders;
};

std::string trim(const std::string &text)
{
    const auto begin = text.find_first_not_of(" \t`");
    const auto end = text.find_last_not_of(" \t`");
    return begin == std::string::npos ? std::string() : text.substr(begin, end - begin + 1);
}

std::vector<std::string> split(const std::string &text, char separator)
{
    std::vector<std::string> parts;
    std::stringstream stream(text);
    std::string part;
    while (std::getline(stream, part, separator))
        parts.push_back(trim(part));
    return parts;
}

std::string withoutSlash(std::string folder)
{
    while (!folder.empty() && folder.back() == '/')
        folder.pop_back();
    return folder;
}

std::string readFile(const fs::path &path)
{
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
}

/// The table under "## Layers" whose header reads | folder | depends on | must not |.
std::map<std::string, Layer> layerTable(std::string *error)
{
    std::istringstream doc(readFile(kSourceDir / "docs/architecture.md"));
    std::map<std::string, std::vector<std::string>> dependsOn;
    std::string line;
    bool inTable = false;
    while (std::getline(doc, line)) {
        if (!inTable) {
            inTable = line.rfind("| folder | depends on |", 0) == 0;
            continue;
        }
        if (line.rfind('|', 0) != 0)
            break;
        const std::vector<std::string> cells = split(line.substr(1), '|');
        if (cells.size() < 2 || cells[0].find_first_not_of("- ") == std::string::npos)
            continue;
        // The folder is the cell's first word: "services/ (between ...)".
        dependsOn[withoutSlash(cells[0].substr(0, cells[0].find(' ')))] = split(cells[1], ',');
    }
    std::map<std::string, Layer> layers;
    if (dependsOn.empty()) {
        *error = "docs/architecture.md has no table headed | folder | depends on | must not |";
        return layers;
    }
    for (const auto &[folder, names] : dependsOn) {
        Layer &layer = layers[folder];
        layer.folder = folder;
        layer.folders.insert(folder);
        for (const std::string &name : names) {
            std::smatch headers;
            if (name == "everything but VTK") {
                for (const auto &row : dependsOn)
                    layer.folders.insert(row.first);
                layer.qt = true;
            } else if (dependsOn.count(withoutSlash(name))) {
                layer.folders.insert(withoutSlash(name));
            } else if (name.rfind("Qt", 0) == 0 || name == "SerialPort" || name == "Sql") {
                layer.qt = true;
            } else if (name == "VTK") {
                layer.vtk = true;
            } else if (std::regex_search(name, headers, std::regex(R"(^([a-z0-9_]+\.h)( and ([a-z0-9_]+\.h))?)"))) {
                layer.systemHeaders.emplace();
                for (std::size_t group : {1u, 3u}) {
                    if (headers[group].matched)
                        layer.systemHeaders->insert(headers[group]);
                }
            }
        }
    }
    // What a folder may include, it may include through what it depends on.
    for (bool grew = true; grew;) {
        grew = false;
        for (auto &[folder, layer] : layers) {
            for (const std::string &other : std::set<std::string>(layer.folders)) {
                for (const std::string &below : layers.at(other).folders)
                    grew |= layer.folders.insert(below).second;
            }
        }
    }
    return layers;
}

/// The table row a product folder (or file's folder) comes under.
const Layer *layerOf(const std::map<std::string, Layer> &layers, const std::string &folder)
{
    const Layer *best = nullptr;
    for (const auto &[name, layer] : layers) {
        const bool within = folder == name || folder.rfind(name + "/", 0) == 0;
        if (within && (!best || name.size() > best->folder.size()))
            best = &layer;
    }
    return best;
}

bool isSource(const fs::path &path)
{
    const std::string ext = path.extension().string();
    return ext == ".cpp" || ext == ".h" || ext == ".c";
}

std::vector<fs::path> productSources()
{
    std::vector<fs::path> files;
    for (const std::string &top : kProductFolders) {
        if (!fs::exists(kSourceDir / top))
            continue;
        for (const auto &entry : fs::recursive_directory_iterator(kSourceDir / top)) {
            if (entry.is_regular_file() && isSource(entry.path()))
                files.push_back(fs::relative(entry.path(), kSourceDir));
        }
    }
    std::sort(files.begin(), files.end());
    return files;
}

std::string folderOf(const fs::path &file) { return file.parent_path().generic_string(); }

/// Where each header file name of the product lives (folders are on the
/// include path by target, so a quoted include names a file, not a path).
std::map<std::string, std::vector<fs::path>> headersByName(const std::vector<fs::path> &files)
{
    std::map<std::string, std::vector<fs::path>> byName;
    for (const fs::path &file : files) {
        if (file.extension() == ".h")
            byName[file.filename().string()].push_back(file);
    }
    return byName;
}

struct Include {
    int line = 0;
    bool quoted = false;
    std::string name;
};

std::vector<Include> includesOf(const fs::path &file)
{
    static const std::regex directive(R"(^\s*#\s*include\s*([<"])([^">]+)[">])");
    std::vector<Include> includes;
    std::ifstream in(kSourceDir / file);
    std::string text;
    for (int number = 1; std::getline(in, text); ++number) {
        std::smatch match;
        if (std::regex_search(text, match, directive))
            includes.push_back({number, match[1] == "\"", match[2]});
    }
    return includes;
}

std::string where(const fs::path &file, int line) { return file.generic_string() + ":" + std::to_string(line); }

// A header under FOLDER/internal/ is part of FOLDER's own target, kept from
// every other folder: FOLDER, or empty for a public header.
std::string internalOwner(const fs::path &header)
{
    const std::string path = header.generic_string();
    const auto at = path.find("/internal/");
    return at == std::string::npos ? std::string() : path.substr(0, at);
}

std::string checkQuoted(const std::map<std::string, Layer> &layers,
                        const std::map<std::string, std::vector<fs::path>> &headers, const fs::path &file,
                        const Layer &from, const Include &include)
{
    const fs::path beside = file.parent_path() / include.name;
    fs::path target;
    if (fs::exists(kSourceDir / beside)) {
        target = beside.lexically_normal();
    } else if (auto found = headers.find(fs::path(include.name).filename().string()); found != headers.end()) {
        if (found->second.size() > 1)
            return where(file, include.line) + ": \"" + include.name + "\" names " +
                   std::to_string(found->second.size()) + " headers of the product; header names must be unique";
        target = found->second.front();
    } else {
        return {}; // not the product's: generated (moc) or a library's
    }
    const std::string folder = folderOf(target);
    const Layer *to = layerOf(layers, folder);
    if (!to)
        return where(file, include.line) + ": \"" + include.name + "\" is in " + folder +
               "/, which the layer table of docs/architecture.md does not name";
    if (!from.folders.count(to->folder))
        return where(file, include.line) + ": " + from.folder + "/ includes " + target.generic_string() + ", but " +
               from.folder + "/ may not depend on " + to->folder + "/ (docs/architecture.md, Layers)";
    if (const std::string owner = internalOwner(target); !owner.empty()) {
        const std::string includer = folderOf(file);
        if (includer != owner && includer.rfind(owner + "/internal", 0) != 0)
            return where(file, include.line) + ": includes " + target.generic_string() + ", internal to " + owner + "/";
    }
    return {};
}

std::string checkSystem(const fs::path &file, const Layer &from, const Include &include)
{
    const std::string &name = include.name;
    const std::string location = where(file, include.line) + ": " + from.folder + "/ includes <" + name + ">";
    if (from.systemHeaders) {
        if (!from.systemHeaders->count(name))
            return location + "; it may include only its own headers and the system headers its row names";
        return {};
    }
    const bool qt = name.size() > 1 && name[0] == 'Q' &&
                    (std::isupper(static_cast<unsigned char>(name[1])) || name.rfind("Qt", 0) == 0);
    if (qt && !from.qt)
        return location + ", a Qt header, and its row of the layer table names no Qt";
    if (name.rfind("vtk", 0) == 0 && !from.vtk)
        return location + ", a VTK header, and only scene3d/ includes VTK";
    return {};
}

class LayerRules : public ::testing::Test {
protected:
    void SetUp() override
    {
        std::string error;
        layers = layerTable(&error);
        ASSERT_TRUE(error.empty()) << error;
        files = productSources();
        ASSERT_FALSE(files.empty()) << "no sources under " << kSourceDir;
    }

    std::map<std::string, Layer> layers;
    std::vector<fs::path> files;
};

TEST_F(LayerRules, TheDocsTableNamesEveryProductFolderAndNoOther)
{
    std::set<std::string> folders;
    for (const fs::path &file : files)
        folders.insert(folderOf(file));
    for (const std::string &folder : folders)
        EXPECT_TRUE(layerOf(layers, folder)) << folder << "/ holds sources and no row of the layer table names it";
    for (const auto &[folder, layer] : layers)
        EXPECT_TRUE(fs::is_directory(kSourceDir / folder))
            << "the layer table names " << folder << "/, which is not a folder";
}

TEST_F(LayerRules, TheTableReadsAsTheRulesSay)
{
    // A guard on the reading itself: the rules the doc states in words.
    ASSERT_TRUE(layers.count("model") && layers.count("device") && layers.count("scene3d") && layers.count("widgets") &&
                layers.count("app") && layers.count("firmware"));
    EXPECT_FALSE(layers.at("model").qt);
    EXPECT_EQ(layers.at("model").folders, std::set<std::string>{"model"});
    EXPECT_FALSE(layers.at("device").folders.count("widgets"));
    EXPECT_FALSE(layers.at("device").folders.count("scene3d"));
    EXPECT_FALSE(layers.at("widgets").folders.count("app"));
    EXPECT_FALSE(layers.at("widgets").vtk);
    EXPECT_TRUE(layers.at("scene3d").vtk);
    EXPECT_FALSE(layers.at("app").vtk);
    EXPECT_EQ(layers.at("firmware").folders, std::set<std::string>{"firmware"});
    ASSERT_TRUE(layers.at("firmware").systemHeaders);
    EXPECT_EQ(*layers.at("firmware").systemHeaders, (std::set<std::string>{"stdint.h", "stddef.h"}));
    for (const auto &[folder, layer] : layers) {
        EXPECT_EQ(layer.vtk, folder == "scene3d") << folder;
    }
}

TEST_F(LayerRules, EveryIncludeIsAnEdgeTheLayerTableAllows)
{
    const auto headers = headersByName(files);
    std::vector<std::string> violations;
    for (const fs::path &file : files) {
        const Layer *from = layerOf(layers, folderOf(file));
        if (!from)
            continue; // reported by TheDocsTableNamesEveryProductFolderAndNoOther
        for (const Include &include : includesOf(file)) {
            const std::string violation =
                include.quoted ? checkQuoted(layers, headers, file, *from, include) : checkSystem(file, *from, include);
            if (!violation.empty())
                violations.push_back(violation);
        }
    }
    std::string report;
    for (const std::string &violation : violations)
        report += violation + "\n";
    EXPECT_TRUE(violations.empty()) << violations.size() << " include(s) against docs/architecture.md:\n" << report;
}

TEST_F(LayerRules, NoProductSourceFileIsOver800Lines)
{
    for (const fs::path &file : files) {
        const std::string text = readFile(kSourceDir / file);
        const auto lines = std::count(text.begin(), text.end(), '\n');
        EXPECT_LE(lines, kMaxLines) << file.generic_string() << ":" << lines << ": over " << kMaxLines
                                    << " lines; split it at its seams";
    }
}

} // namespace
