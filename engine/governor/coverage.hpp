// What a suite of decisions reached (`ethos test --coverage`, docs/testing.md): the rules that
// fired, the cases retrieved and the branches of the governor's code taken (its `if` and `match`
// expressions, the evaluator's among them), against everything the governor has. A
// CoverageRecorder is the sink a Workspace is given (Workspace::set_coverage); Coverage merges what
// recorders saw over every governor a suite ran, by where each thing stands in its file, so that a
// policy loaded for many scenario files counts once.
#pragma once

#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "engine/governor/governor.hpp"

namespace ethos::governor {

// What one workspace's decisions reached, as indices into its governor's program and case base.
class CoverageRecorder final : public CoverageSink {
public:
    void branch(NodeId node, std::uint32_t arm) override { branches_.emplace(node, arm); }
    void rule_fired(std::size_t rule) override { rules_.insert(rule); }
    void case_retrieved(std::size_t index) override { cases_.insert(index); }

    const std::set<std::pair<NodeId, std::uint32_t>>& branches() const { return branches_; }
    const std::set<std::size_t>& rules() const { return rules_; }
    const std::set<std::size_t>& cases() const { return cases_; }

private:
    std::set<std::pair<NodeId, std::uint32_t>> branches_;
    std::set<std::size_t> rules_, cases_;
};

// A rule, a case or a branch: where it stands and what it is.
struct CoverageItem {
    std::string file;                // as the sources (or the case base) name it
    std::uint32_t line = 0, column = 0;   // column 0: a case, named by its line
    std::string what;                // "rule 3 (…its text…)", "case 17", "the else branch of an `if`"
    bool reached = false;
};

class Coverage {
public:
    // Everything `governor` has, and what `hits` (a recorder given to one of its workspaces) saw.
    void add(const Governor& governor, const CoverageRecorder& hits);

    enum class Kind : std::uint8_t { rule, case_, branch };
    // Every item of a kind, by file, line and column, each once.
    std::vector<CoverageItem> items(Kind kind) const;

private:
    using Key = std::tuple<std::string, std::uint32_t, std::uint32_t, std::string>;
    std::map<Key, bool> kinds_[3];
    void note(Kind kind, CoverageItem item);
};

}  // namespace ethos::governor
