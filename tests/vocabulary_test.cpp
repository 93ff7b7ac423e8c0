// The engine knows no dilemma: no word of one is in grammar/, engine/, render/, api/, server/ or
// cli/. A dilemma is `.policy` and `.scenario` files (docs/architecture.md); the moment the engine
// names a medicine or a camera, a second dilemma inherits the first one's assumptions.
//
// What counts:
// - Every file of those folders, comments included. A comment's example is what the next reader
//   copies, and an example drawn from one dilemma reads as the engine's knowledge of it; the
//   examples there use neutral names (`safety`, `open_door`, `caution`) instead.
// - The words are the dilemmas' own: their domain's nouns and verbs (policies/medication/*.policy),
//   and the vocabulary of the tele-presence dilemma (its SPEC: its people, places, actions and
//   character keys), matched case-insensitively as whole words, a word being letters between
//   non-letters (so `took_meds` holds `meds`, `DoseTimer` does not hold `dose`), with the
//   endings listed below (`snoozes`, `reminders`).
// - `wellbeing` and `autonomy` are the paper's stakeholder values, and in that sense generic; but
//   the engine knows values only as names a policy declares, never one value by name, so both
//   are listed: a policy's value named in the engine is the same leak as a medicine. Likewise the
//   medication dilemma's trait `risk_propensity` and its characters' names (`arw`, `wr`).
// - Not listed: ordinary programming words that the dilemmas also use: `caller`, `receiver`,
//   `worker`, `friend`, `family` (a distribution's), `other`, `call`, `message`, `step`, `day`,
//   `time`, `risk`, `value`, `care`. `care` is the engine's own domain (care robots), not a dilemma.
#include <doctest/doctest.h>

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "golden.hpp"

namespace ethos::test {
namespace {

// The medication-reminder dilemma (policies/medication/).
constexpr std::string_view medication[] = {
    "medication", "medicine", "meds",      "snooze",          "reminder", "remind", "dose",        "careworker",  "care_worker",
    "care-worker", "insulin", "painkiller", "followup",       "wellbeing", "autonomy", "risk_propensity", "arw", "wr", "resident"};

// The tele-presence dilemma (../shared/reference/telepresence/SPEC.md's vocabulary).
constexpr std::string_view telepresence[] = {
    "telepresence", "tele-presence", "tele_presence", "privacy",      "camera",       "patient",      "bedroom",
    "bathroom",     "kitchen",       "doctor",        "caregiver",    "take_call",    "decline_call", "on_call",
    "control_bias", "with_company",  "move_forward",  "calling_resident"};

// The folders that must not know a dilemma.
constexpr std::string_view folders[] = {"grammar", "engine", "render", "api", "server", "cli"};

// The endings a word may carry and still be the word.
constexpr std::string_view endings[] = {"", "s", "es", "d", "ed", "er", "ers", "ing"};

bool letter(char c) { return std::isalpha(static_cast<unsigned char>(c)) != 0; }

// Where `word` (lower case, its parts joined by `_`) starts a whole word of `lower` (the text
// lowered), ending with one of the endings; npos when nowhere. A `_` inside `word` matches a `_`
// of the text, so `take_call` is found in `take_call` but not in `take` alone.
std::size_t find_word(const std::string& lower, std::string_view word) {
    for (std::size_t at = lower.find(word); at != std::string::npos; at = lower.find(word, at + 1)) {
        if (at > 0 && letter(lower[at - 1])) continue;
        const std::size_t after = at + word.size();
        std::size_t end = after;
        while (end < lower.size() && letter(lower[end])) ++end;
        const std::string_view rest(lower.data() + after, end - after);
        for (std::string_view e : endings)
            if (rest == e) return at;
    }
    return std::string::npos;
}

std::string lowered(std::string s) {
    for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

// Every hit in `text` of a listed word, as "PATH:LINE: `word` (DILEMMA)".
std::string hits(const std::string& path, const std::string& text) {
    std::string out;
    std::istringstream in(text);
    std::string line;
    for (int n = 1; std::getline(in, line); ++n) {
        const std::string lower = lowered(line);
        auto scan = [&](const auto& words, const char* dilemma) {
            for (std::string_view w : words)
                if (find_word(lower, w) != std::string::npos) out += fmt::format("{}:{}: `{}` ({})\n", path, n, w, dilemma);
        };
        scan(medication, "medication");
        scan(telepresence, "tele-presence");
    }
    return out;
}

}  // namespace

TEST_CASE("vocabulary: a word is found whole, with its endings, and only so") {
    CHECK(hits("x", "// snoozes the reminder\n") == "x:1: `snooze` (medication)\nx:1: `reminder` (medication)\nx:1: `remind` (medication)\n");
    CHECK(hits("x", "took_meds = Camera;\n") == "x:1: `meds` (medication)\nx:1: `camera` (tele-presence)\n");
    CHECK(hits("x", "DoseTimer medicinal remindful nurse caller receiver family\n").empty());
    CHECK(hits("x", "a take_call\nb take it\n") == "x:1: `take_call` (tele-presence)\n");
    CHECK(hits("x", "\"arw\" awry; wr.\n") == "x:1: `arw` (medication)\nx:1: `wr` (medication)\n");
}

TEST_CASE("vocabulary: no word of a dilemma in grammar/, engine/, render/, api/, server/ or cli/") {
    namespace fs = std::filesystem;
    std::string problems;
    std::size_t files = 0;
    for (std::string_view folder : folders) {
        const fs::path dir = source_dir() / folder;
        REQUIRE_MESSAGE(fs::is_directory(dir), std::string(folder));
        std::vector<fs::path> paths;
        for (const auto& entry : fs::recursive_directory_iterator(dir))
            if (entry.is_regular_file()) paths.push_back(entry.path());
        std::sort(paths.begin(), paths.end());
        for (const fs::path& p : paths) {
            std::ifstream in(p, std::ios::binary);
            std::ostringstream text;
            text << in.rdbuf();
            ++files;
            problems += hits(fs::relative(p, source_dir()).generic_string(), text.str());
        }
    }
    CHECK_MESSAGE(problems.empty(), "words of a dilemma in the engine (see tests/vocabulary_test.cpp for why each counts):\n", problems);
    CHECK(files > 150);   // the walk found the tree
}

}  // namespace ethos::test
