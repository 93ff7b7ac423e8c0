// Errors as values: a small result type for a call that may fail, and the problems (errors and
// warnings, each with its place) that loading a policy reports. Nothing here throws.
//
// Asking a Result for what it does not hold — value() (or ->) of an error, error() of a value,
// Status::error() of a success — is a bug of the calling program, not a failure to handle: it is
// checked in every build, and it prints `ethos: Result::value() called on an error: MESSAGE` on
// stderr and calls std::abort(). Test ok() (or the Result as a bool) first.
#pragma once

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace ethos {

namespace detail {
// The end of a program that broke a Result's contract (above): said on stderr, then abort.
[[noreturn]] inline void result_misuse(const char* what, const std::string* message) {
    std::fputs("ethos: ", stderr);
    std::fputs(what, stderr);
    if (message) {
        std::fputs(": ", stderr);
        std::fputs(message->c_str(), stderr);
    }
    std::fputs("\n", stderr);
    std::abort();
}
}  // namespace detail

// One failure, as a whole sentence naming the file, line, flag or JSON path where one is known.
struct Error {
    std::string message;
};

// A value or an Error (g++ 12 has no std::expected in C++20).
template <typename T>
class [[nodiscard]] Result {
public:
    Result(T value) : v_(std::move(value)) {}
    Result(Error error) : v_(std::move(error)) {}

    bool ok() const { return v_.index() == 0; }
    explicit operator bool() const { return ok(); }
    // The value; only when ok() (else the program stops, above).
    T& value() & { return *expect_value(); }
    const T& value() const& { return *expect_value(); }
    T&& value() && { return std::move(*expect_value()); }
    // The error; only when !ok().
    const Error& error() const {
        const Error* e = std::get_if<1>(&v_);
        if (!e) detail::result_misuse("Result::error() called on a value", nullptr);
        return *e;
    }
    T* operator->() { return expect_value(); }
    const T* operator->() const { return expect_value(); }

private:
    std::variant<T, Error> v_;

    T* expect_value() {
        if (T* v = std::get_if<0>(&v_)) return v;
        detail::result_misuse("Result::value() called on an error", &std::get_if<1>(&v_)->message);
    }
    const T* expect_value() const {
        if (const T* v = std::get_if<0>(&v_)) return v;
        detail::result_misuse("Result::value() called on an error", &std::get_if<1>(&v_)->message);
    }
};

// Success, or an Error.
class [[nodiscard]] Status {
public:
    Status() = default;
    Status(Error error) : error_(std::move(error)) {}

    bool ok() const { return !error_; }
    explicit operator bool() const { return ok(); }
    // The error; only when !ok() (else the program stops, above).
    const Error& error() const {
        if (!error_) detail::result_misuse("Status::error() called on a success", nullptr);
        return *error_;
    }

private:
    std::optional<Error> error_;
};

enum class Severity { error, warning };

// A place in a source file: 1-based lines, columns in code points; line 0 when no text is
// involved (a file that is missing).
struct Place {
    std::string file;              // as the program named it; may be empty
    std::uint32_t line = 0, column = 0;
    std::uint32_t end_line = 0, end_column = 0;
};

// A diagnostic of the language (docs/diagnostics.md lists every code), placed in its file.
struct Problem {
    struct Note {
        Place at;
        std::string message;
    };
    Severity severity = Severity::error;
    std::string code;              // "E0301"; stable; empty for a case base that cannot be read
    Place at;
    std::string message;
    std::string help;              // empty when there is nothing to add
    std::vector<Note> notes;       // other places involved
    std::string text;              // rendered as `ethos check` prints it: place, message, the line, help
};

// What loading gives: the value when every file checked, and the problems found either way
// (warnings may come with a value; errors never do). Problems are in file and position order.
template <typename T>
struct Loaded {
    std::optional<T> value;
    std::vector<Problem> problems;
    std::size_t unlisted = 0;      // problems past the first 200, counted and not listed

    bool ok() const { return value.has_value(); }
    explicit operator bool() const { return ok(); }
    // Every problem's text, in order: what a person reads.
    std::string text() const {
        std::string out;
        for (const Problem& p : problems) out += p.text;
        return out;
    }
};

}  // namespace ethos
