// A plain driver for a fuzz target: feeds each input file to the target's entry point
// (LLVMFuzzerTestOneInput) once, without libFuzzer, so that every build replays the kept corpora
// (fuzz/corpus/<target>/) as regression tests and an input that once crashed a target can never
// crash it again unnoticed.
//
//   fuzz_replay_<target> FILE|FOLDER…
//
// Folders are read one level deep and their files taken in name order. Each input's name is
// printed before it runs, so that a crash (a sanitizer report, an uncaught exception, abort(): the
// targets' findings, fuzz/common.hpp) names its input as the last line before it. Exit status 0
// when every input ran, 1 when there was none to run or one could not be read.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <system_error>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

namespace fs = std::filesystem;

bool collect(const fs::path& arg, std::vector<fs::path>& out) {
    std::error_code ec;
    if (fs::is_directory(arg, ec)) {
        std::vector<fs::path> files;
        for (const fs::directory_entry& e : fs::directory_iterator(arg, ec))
            if (e.is_regular_file(ec)) files.push_back(e.path());
        if (ec) {
            std::fprintf(stderr, "fuzz replay: %s: cannot read the folder: %s\n", arg.c_str(), ec.message().c_str());
            return false;
        }
        std::sort(files.begin(), files.end());
        out.insert(out.end(), files.begin(), files.end());
        return true;
    }
    if (fs::is_regular_file(arg, ec)) {
        out.push_back(arg);
        return true;
    }
    std::fprintf(stderr, "fuzz replay: %s: expected an input file or a folder of inputs\n", arg.c_str());
    return false;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: %s FILE|FOLDER…\n", argv[0]);
        return 2;
    }
    std::vector<fs::path> inputs;
    // Absolute paths: a target may change the working directory (cli does, into its scratch folder).
    for (int i = 1; i < argc; ++i)
        if (!collect(fs::absolute(argv[i]), inputs)) return 1;
    if (inputs.empty()) {
        std::fprintf(stderr, "fuzz replay: no input to replay: a replay of nothing tests nothing\n");
        return 1;
    }
    std::string bytes;
    for (const fs::path& input : inputs) {
        std::ifstream in(input, std::ios::binary);
        bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
        if (!in.good() && !in.eof()) {
            std::fprintf(stderr, "fuzz replay: %s: cannot read the input\n", input.c_str());
            return 1;
        }
        std::fprintf(stderr, "replaying %s\n", input.c_str());
        // A copy of its own, as libFuzzer gives: a target that reads past the end is caught.
        const std::vector<std::uint8_t> data(bytes.begin(), bytes.end());
        LLVMFuzzerTestOneInput(data.data(), data.size());
    }
    std::printf("fuzz replay: %zu inputs replayed, none crashed\n", inputs.size());
    return 0;
}
