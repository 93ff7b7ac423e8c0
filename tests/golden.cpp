#include "golden.hpp"

#include <algorithm>
#include <array>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <sys/wait.h>

namespace ethos::test {

std::filesystem::path source_dir() { return ETHOS_SOURCE_DIR; }

std::filesystem::path ethos_binary() { return ETHOS_BINARY; }

Run run_ethos(const std::filesystem::path& dir, const std::string& args) { return run_binary(ethos_binary(), dir, args); }

Run run_binary(const std::filesystem::path& binary, const std::filesystem::path& dir, const std::string& args) {
    const std::string command = "cd '" + dir.string() + "' && '" + binary.string() + "' " + args + " 2>&1";
    Run run;
    FILE* pipe = popen(command.c_str(), "r");
    if (!pipe) return run;
    std::array<char, 4096> buffer{};
    std::size_t n = 0;
    while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) run.output.append(buffer.data(), n);
    const int status = pclose(pipe);
    run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    const std::string share = (binary.parent_path() / "share" / "ethos").string();
    for (std::size_t at = run.output.find(share); at != std::string::npos; at = run.output.find(share, at))
        run.output.replace(at, share.size(), "<share/ethos>");
    return run;
}

std::string read_file(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

std::vector<std::filesystem::path> files_with(const std::filesystem::path& dir, const std::vector<std::string>& suffixes) {
    std::vector<std::filesystem::path> out;
    if (!std::filesystem::exists(dir)) return out;
    for (const auto& entry : std::filesystem::recursive_directory_iterator(dir)) {
        if (!entry.is_regular_file()) continue;
        const std::string name = entry.path().filename().string();
        for (const std::string& s : suffixes)
            if (name.size() > s.size() && name.ends_with(s)) out.push_back(entry.path());
    }
    std::sort(out.begin(), out.end());
    return out;
}

std::string line_diff(const std::string& expected, const std::string& actual) {
    auto lines = [](const std::string& s) {
        std::vector<std::string> out;
        std::istringstream in(s);
        for (std::string line; std::getline(in, line);) out.push_back(line);
        return out;
    };
    const auto e = lines(expected), a = lines(actual);
    std::string out;
    const std::size_t n = std::max(e.size(), a.size());
    for (std::size_t i = 0; i < n; ++i) {
        const std::string* el = i < e.size() ? &e[i] : nullptr;
        const std::string* al = i < a.size() ? &a[i] : nullptr;
        if (el && al && *el == *al) continue;
        if (el) out += "-" + *el + "\n";
        if (al) out += "+" + *al + "\n";
    }
    return out;
}

}  // namespace ethos::test
