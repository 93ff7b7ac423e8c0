// What the fuzz targets share: where the project's files are, a private scratch folder for the
// targets whose engine entry point reads a file, and the shipped policies and scenarios loaded
// once through the public API (ethos/ethos.hpp, ethos/scenarios.hpp).
//
// A target reports a finding by crashing: a sanitizer report, an uncaught exception, or abort()
// after printing what property failed. Everything else (any diagnostic, any Error) is a pass.
#pragma once

#include <unistd.h>

// A sanitizer's runtime is there under libFuzzer and in a sanitized build's corpus replay
// (fuzz/replay), not in a plain build's.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define ETHOS_FUZZ_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define ETHOS_FUZZ_SANITIZED 1
#endif
#endif
#ifdef ETHOS_FUZZ_SANITIZED
#include <sanitizer/common_interface_defs.h>
#endif

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

#include "ethos/ethos.hpp"
#include "ethos/scenarios.hpp"

namespace ethos::fuzz {

namespace fs = std::filesystem;

inline fs::path source_dir() { return ETHOS_SOURCE_DIR; }

// A folder of this process's own, removed at exit: /tmp/ethos-fuzz-<target>-<pid>.
inline const fs::path& scratch_dir(const char* target) {
    static const fs::path dir = [&] {
        fs::path d = fs::temp_directory_path() / ("ethos-fuzz-" + std::string(target) + "-" + std::to_string(::getpid()));
        fs::remove_all(d);
        fs::create_directories(d);
        return d;
    }();
    // Registered after `dir` is constructed, so it runs before `dir` is destroyed.
    static const bool removed_at_exit = std::atexit([] {
        std::error_code ec;
        fs::remove_all(scratch_dir(""), ec);
    }) == 0;
    (void)removed_at_exit;
    return dir;
}

// Sends the sanitizers' reports to `fd` (a target that silences stderr keeps them visible); a
// plain build has none to send.
inline void send_sanitizer_reports_to([[maybe_unused]] int fd) {
#ifdef ETHOS_FUZZ_SANITIZED
    __sanitizer_set_report_fd(reinterpret_cast<void*>(static_cast<std::intptr_t>(fd)));
#endif
}

// Writes `bytes` to `path` exactly; aborts if the scratch folder is unusable (not a finding of
// the engine, but a fuzz run that tests nothing must not look clean).
inline void write_bytes(const fs::path& path, std::string_view bytes) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();
    if (!out) {
        std::fprintf(stderr, "fuzz: cannot write %s\n", path.c_str());
        std::abort();
    }
}

// Reports a broken property and stops the run, so that libFuzzer saves the input.
[[noreturn]] inline void finding(const char* what, std::string_view detail = {}) {
    std::fprintf(stderr, "\nfuzz finding: %s\n", what);
    std::fwrite(detail.data(), 1, detail.size(), stderr);
    std::fputc('\n', stderr);
    std::abort();
}

// Loads a shipped policy (checked, compiled, its case base loaded) with the built-in standard
// library; aborts on any problem, since the shipped files must pass.
inline Policy load_policy(const fs::path& file, const LoadOptions& options = {}) {
    Loaded<Policy> policy = Policy::load(file, options);
    if (!policy) finding("a shipped policy does not load", policy.text());
    return std::move(*policy.value);
}

// The same for a shipped scenario file and the policy it names.
inline Scenarios load_scenarios(const fs::path& file) {
    Loaded<Scenarios> scenarios = Scenarios::load(file);
    if (!scenarios) finding("a shipped scenario file does not load", scenarios.text());
    if (!scenarios.value->has_governor()) finding("a shipped scenario file loaded without a governor");
    return std::move(*scenarios.value);
}

// What a generated policy around one behaviour needs besides its own inputs and definitions: the
// behaviour `act`, three traits and a middling character, two values of 0.5, no risk, a knowledge
// base of one case in `case_file` (beside the policy, case_id,action,ok,why) and the governor
// `name`, left open for the caller's own properties and its closing brace.
inline std::string one_behaviour_governor(const std::string& name, const std::string& case_file) {
    return R"(
behaviour act "ACT";

traits {
    wellbeing: number in [0, 10];
    autonomy: number in [0, 10];
    risk_propensity: number in [0, 10];
}

character middling {
    wellbeing: 5;
    autonomy: 5;
    risk_propensity: 5;
}

value autonomy {
    trait: autonomy;
    utility: 0.5;
}

value wellbeing {
    trait: wellbeing;
    utility: 0.5;
}

def the_risk: number = 0.0;

knowledge cases {
    source: ")" + case_file + R"(";
    label: "ok";
    intention: "why";
    k: 1;
    weight: 1.0;
    partition: "action";
    feature action: categorical = candidate;
}

governor )" + name + R"( {
    values: [autonomy, wellbeing];
    positive_threshold: t_positive;
    negative_threshold: t_negative;
    risk: the_risk;
    risk_threshold: risk_threshold(traits.risk_propensity);
    knowledge: cases;
    explanations: plain;
)";
}

// The scratch folder of `target` with that one case written into `case_file`, made on the first
// call (each target is its own process and calls it with one name).
inline const fs::path& one_behaviour_folder(const char* target, const char* case_file) {
    static const fs::path dir = [&] {
        const fs::path d = scratch_dir(target);
        write_bytes(d / case_file, "case_id,action,ok,why\n1,act,1,autonomy\n");
        return d;
    }();
    return dir;
}

}  // namespace ethos::fuzz
