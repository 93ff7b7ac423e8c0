// The scenario interpreter: steps a world's agents in declared order, once per step, up to the
// step limit; keeps their mailboxes and the message history; asks the governor at every
// `decide` with the candidates in the order they were proposed; runs the handler of the executed
// behaviour; and records it all in a Trace. Deterministic: no clock, no hashing, and the random
// draws of the world come from the run's own generator, seeded by Setup::seed.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "engine/governor/governor.hpp"
#include "engine/scenario/program.hpp"
#include "engine/scenario/trace.hpp"

namespace ethos::scenario {

// A whole run's budget of operations, its world's and its governor's decisions' together
// (docs/reliability.md): steps and decisions each have their own, and this bounds a run of many
// steps that each stay within theirs. About a hundred seconds of work.
inline constexpr std::uint64_t max_run_operations = 10'000'000'000;

// What one run uses, everything resolved: params aligned with the world's, traits with the
// governor's.
struct Setup {
    std::uint32_t scenario = 0;
    std::string character;                 // its name, for the trace
    std::vector<double> traits;
    std::vector<graph::Value> params;
    std::int64_t steps = 0;
    // The seed of the run's random generator as decimal text (the scenario's `seed`, or --seed);
    // empty: none, and a draw is a fault.
    std::string seed;
    std::uint64_t max_operations = max_run_operations;   // an embedder (or a test) may ask for less
};

struct ExpectationResult {
    std::string text;                      // the expression as written
    Range range;
    bool passed = false;
    std::string detail;                    // for a failed comparison: what each side was
};

class Interpreter {
public:
    // `governor` must decide with the governor built from `run.governor` (its program gives the
    // types and behaviours); it is the interpreter's own while it runs.
    Interpreter(const scenario::RunProgram& run, governor::Workspace& governor);
    ~Interpreter();

    // The scenario's own settings: its character (or `character` when given), its `set`s, its
    // step limit. Fails on an unknown character.
    Result<Setup> setup(std::uint32_t scenario, const std::optional<std::string>& character = std::nullopt) const;
    // The same for given traits (the scenario's own `set`s of traits still win), shown as `label`.
    Setup setup_for(std::uint32_t scenario, std::vector<double> traits, std::string label) const;

    Trace run(const Setup& setup);

    // The scenario's `expect` items over a finished run.
    std::vector<ExpectationResult> expectations(const Setup& setup, const Trace& trace);

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace ethos::scenario
