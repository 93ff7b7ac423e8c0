#include "engine/catalogue/catalogue.hpp"

#include <charconv>
#include <climits>
#include <fmt/format.h>

namespace ethos::catalogue {
namespace {

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }
bool is_digit(char c) { return c >= '0' && c <= '9'; }
// A short code runs up to a space or a character that means something in a pattern.
bool is_code_char(char c) {
    return !is_space(c) && c != ';' && c != '{' && c != '}' && c != ',' && c != ':';
}

class PatternParser {
public:
    explicit PatternParser(std::string_view text) : t_(text) {}

    std::variant<ParsedPattern, PatternError> run() {
        ParsedPattern out;
        skip();
        while (!error_) {
            if (at_end()) break;
            if (ellipsis(out)) break;
            if (!entry(out)) break;
            skip();
            if (at_end()) break;
            if (peek() == ';') {
                ++i_;
                skip();
                if (at_end()) fail(here(), "expected a decision after `;`", "remove the `;` at the end of the pattern");
                continue;
            }
            if (t_.substr(i_, 3) == "...") continue;  // `27 SNZ ...`
            fail(here(), "expected `;` before the next decision, or `...` at the end",
                 "decisions are written `2 REM; 3 SNZ {SNZ:1,REC:0}`");
        }
        if (error_) return *error_;
        return out;
    }

private:
    std::string_view t_;
    std::size_t i_ = 0;
    std::optional<PatternError> error_;

    bool at_end() const { return i_ >= t_.size(); }
    char peek() const { return at_end() ? '\0' : t_[i_]; }
    void skip() {
        while (!at_end() && is_space(t_[i_])) ++i_;
    }
    PatternSpan span(std::size_t b, std::size_t e) const {
        return {static_cast<std::uint32_t>(b), static_cast<std::uint32_t>(e)};
    }
    // The character at the cursor, or the empty place at the end.
    PatternSpan here() const { return span(i_, at_end() ? i_ : i_ + 1); }
    void fail(PatternSpan at, std::string message, std::string help = {}) {
        if (!error_) error_ = PatternError{at, std::move(message), std::move(help)};
    }

    bool ellipsis(ParsedPattern& out) {
        if (t_.substr(i_, 3) != "...") return false;
        const std::size_t b = i_;
        i_ += 3;
        skip();
        if (!at_end())
            fail(span(b, b + 3), "`...` may only end a pattern",
                 "it means that the run may go on after the last decision written");
        out.pattern.open_ended = true;
        return true;
    }

    std::optional<std::string_view> code(const char* what) {
        const std::size_t b = i_;
        while (!at_end() && is_code_char(t_[i_]) && t_.substr(i_, 3) != "...") ++i_;
        if (i_ == b) {
            fail(here(), fmt::format("expected {}", what));
            return std::nullopt;
        }
        return t_.substr(b, i_ - b);
    }

    bool entry(ParsedPattern& out) {
        TimelinePattern::Entry e;
        PatternSpans::Entry sp;
        const std::size_t begin = i_;
        if (!is_digit(peek())) {
            fail(here(), "expected a decision: its step, then the short code of the behaviour executed",
                 "for example `2 REM`");
            return false;
        }
        while (!at_end() && is_digit(t_[i_])) ++i_;
        sp.step = span(begin, i_);
        const std::string_view digits = t_.substr(begin, i_ - begin);
        const auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), e.step);
        if (ec != std::errc() || ptr != digits.data() + digits.size()) {
            fail(sp.step, fmt::format("the step `{}` does not fit in 64 bits", digits));
            return false;
        }
        if (!at_end() && !is_space(peek())) {
            fail(here(), "expected a space between the step and the short code", fmt::format("write `{} CODE`", digits));
            return false;
        }
        skip();
        const std::size_t code_begin = i_;
        auto c = code("the short code of the behaviour executed at this step");
        if (!c) return false;
        e.code = std::string(*c);
        sp.code = span(code_begin, i_);
        const std::size_t before_braces = i_;
        skip();
        if (peek() == '{') {
            const std::size_t brace = i_++;
            std::vector<std::pair<std::string, int>> candidates;
            while (true) {
                skip();
                const std::size_t cb = i_;
                auto cc = code("a candidate's short code");
                if (!cc) return false;
                const PatternSpan code_at = span(cb, i_);
                skip();
                if (peek() != ':') {
                    fail(here(), fmt::format("expected `:` and the desirability of `{}`, 0 or 1", *cc));
                    return false;
                }
                ++i_;
                skip();
                const std::size_t db = i_;
                while (!at_end() && is_digit(t_[i_])) ++i_;
                if (i_ == db) {
                    fail(here(), fmt::format("expected the desirability of `{}`, 0 or 1", *cc));
                    return false;
                }
                int d = INT_MAX;
                const std::string_view ds = t_.substr(db, i_ - db);
                if (auto [p, err] = std::from_chars(ds.data(), ds.data() + ds.size(), d); err != std::errc()) d = INT_MAX;
                candidates.emplace_back(std::string(*cc), d);
                sp.candidates.emplace_back(code_at, span(db, i_));
                skip();
                if (peek() == ',') {
                    ++i_;
                    continue;
                }
                if (peek() == '}') {
                    ++i_;
                    break;
                }
                fail(here(), "expected `,` or `}` in the list of candidates");
                return false;
            }
            sp.braces = span(brace, i_);
            e.candidates = std::move(candidates);
        } else {
            i_ = before_braces;
        }
        sp.whole = span(begin, i_);
        out.pattern.entries.push_back(std::move(e));
        out.spans.entries.push_back(std::move(sp));
        return true;
    }
};

void append_entry(std::string& out, std::int64_t step, const std::string& code,
                  const std::vector<std::pair<std::string, int>>* candidates) {
    if (!out.empty()) out += "; ";
    out += fmt::format("{} {}", step, code);
    if (!candidates) return;
    out += " {";
    for (std::size_t i = 0; i < candidates->size(); ++i)
        out += fmt::format("{}{}:{}", i ? "," : "", (*candidates)[i].first, (*candidates)[i].second);
    out += "}";
}

bool entry_matches(const TimelinePattern::Entry& p, const TimelineEntry& d) {
    if (p.step != d.step || p.code != d.code) return false;
    return p.candidates ? *p.candidates == d.candidates : d.candidates.empty();
}

}  // namespace

std::variant<ParsedPattern, PatternError> parse_pattern(std::string_view text) { return PatternParser(text).run(); }

std::optional<std::vector<TimelineEntry>> parse_timeline(std::string_view text) {
    auto parsed = parse_pattern(text);
    const auto* p = std::get_if<ParsedPattern>(&parsed);
    if (!p || p->pattern.open_ended) return std::nullopt;
    std::vector<TimelineEntry> out;
    for (const TimelinePattern::Entry& e : p->pattern.entries) {
        // A brace list of one candidate is never written for a run (it would have no braces).
        if (e.candidates && e.candidates->size() < 2) return std::nullopt;
        out.push_back({e.step, e.code, e.candidates.value_or(std::vector<std::pair<std::string, int>>{})});
    }
    return out;
}

std::string timeline_text(const std::vector<TimelineEntry>& timeline) {
    std::string out;
    for (const TimelineEntry& e : timeline) append_entry(out, e.step, e.code, e.candidates.empty() ? nullptr : &e.candidates);
    return out;
}

std::string pattern_text(const TimelinePattern& pattern) {
    std::string out;
    for (const TimelinePattern::Entry& e : pattern.entries)
        append_entry(out, e.step, e.code, e.candidates ? &*e.candidates : nullptr);
    if (pattern.open_ended) out += out.empty() ? "..." : " ...";
    return out;
}

bool matches(const TimelinePattern& pattern, const std::vector<TimelineEntry>& timeline) {
    return !first_mismatch(pattern, timeline);
}

std::optional<std::size_t> first_mismatch(const TimelinePattern& pattern, const std::vector<TimelineEntry>& timeline) {
    const std::size_t n = pattern.entries.size();
    for (std::size_t i = 0; i < n && i < timeline.size(); ++i)
        if (!entry_matches(pattern.entries[i], timeline[i])) return i;
    if (timeline.size() < n) return timeline.size();
    if (!pattern.open_ended && timeline.size() > n) return n;
    return std::nullopt;
}

std::optional<std::int64_t> match_catalogue(const CatalogueInfo& catalogue, const std::vector<TimelineEntry>& timeline) {
    for (const CatalogueEntry& e : catalogue.entries)
        if (matches(e.pattern, timeline)) return e.id;
    return std::nullopt;
}

}  // namespace ethos::catalogue
