// What `tune`, `sweep` and `lint` share: a session with an explorer over its character space,
// the catalogue that names behaviours, and the command-line pieces that pick scenarios and fix
// traits. Problems are reported on stderr, naming the flag or file:line:col.
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cli/session.hpp"
#include "engine/analysis/explorer.hpp"
#include "engine/scenario/interpreter.hpp"

namespace ethos::cli {


struct Analysis {
    Common common;                                     // how errors are printed
    std::unique_ptr<Session> session;
    std::unique_ptr<analysis::Explorer> explorer;
    analysis::Box space;                               // the traits' ranges, fixed traits pinned
    const scenario::CatalogueDesc* catalogue = nullptr;   // null when the program has none
    std::map<std::uint32_t, analysis::Exploration> explored;

    const governor::Program& program() const { return session->governor->program(); }
    // The exploration of `scenario` over `space`, done once; null after an error on stderr.
    const analysis::Exploration* exploration(std::uint32_t scenario);
};

// Null when the files, the flags or the policy's shape are wrong (the error is on stderr).
std::unique_ptr<Analysis> open_analysis(const Common& common, const AnalysisFlags& options, int& exit);

// The scenario of the program named `name`; else an error on stderr naming `flag`.
std::optional<std::uint32_t> scenario_named(const Analysis& a, const std::string& name, const std::string& flag);

}  // namespace ethos::cli
