// The subcommands of `ethos`. Each returns the process exit code.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace ethos::cli {

enum Exit : int { ok = 0, failed = 1, bad_input = 2, internal = 3 };

struct Common {
    std::string error_format = "text";  // text | json
    std::filesystem::path stdlib_dir;
};

int run_check(const Common& common, const std::vector<std::string>& files, bool deny_warnings);
int run_fmt(const Common& common, const std::vector<std::string>& files, bool check, bool write);
int run_dump(const Common& common, const std::string& stage, const std::string& file);

struct DecideOptions {
    std::string policy;
    std::string input;
    std::string format = "text";   // text | json
    std::string character;         // overrides the input's
    std::string kb;                // overrides the policy's case file
    std::string governor;          // when the policy has several
};

int run_decide(const Common& common, const DecideOptions& options);

}  // namespace ethos::cli
