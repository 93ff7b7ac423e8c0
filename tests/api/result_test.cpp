// Result's contract (ethos/result.hpp): asking for what it does not hold stops the program with
// a message, in every build; it never throws. Each misuse runs in a child process.
#include "ethos/result.hpp"

#include <doctest/doctest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <string>
#include <utility>

using namespace ethos;

namespace {

struct Ended {
    int status = 0;
    std::string err;
};

// Runs `body` in a forked child whose stderr is captured; the child's SIGABRT is the default one,
// not the test framework's crash handler, so that the parent sees the abort itself.
template <typename F>
Ended in_child(F body) {
    int fds[2];
    REQUIRE(::pipe(fds) == 0);
    const pid_t pid = ::fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
        std::signal(SIGABRT, SIG_DFL);
        ::dup2(fds[1], 2);
        ::close(fds[0]);
        body();
        ::_exit(0);
    }
    ::close(fds[1]);
    Ended out;
    char buffer[512];
    for (ssize_t n; (n = ::read(fds[0], buffer, sizeof buffer)) > 0;) out.err.append(buffer, static_cast<std::size_t>(n));
    ::close(fds[0]);
    ::waitpid(pid, &out.status, 0);
    return out;
}

bool aborted(const Ended& e) { return WIFSIGNALED(e.status) && WTERMSIG(e.status) == SIGABRT; }

}  // namespace

TEST_CASE("api: Result::value() of an error, error() of a value and Status::error() of a success abort, saying which, and never throw") {
    const Result<int> failed = Error{"the policy has no input `remider`"};
    Ended e = in_child([&] { (void)failed.value(); });
    CHECK(aborted(e));
    CHECK(e.err == "ethos: Result::value() called on an error: the policy has no input `remider`\n");
    Result<std::string> moved_from = Error{"blackboard.missed: expected an int"};
    e = in_child([&] { (void)std::move(moved_from).value(); });
    CHECK(aborted(e));
    CHECK(e.err == "ethos: Result::value() called on an error: blackboard.missed: expected an int\n");
    e = in_child([&] { (void)moved_from->size(); });
    CHECK(aborted(e));
    const Result<int> fine = 7;
    e = in_child([&] { (void)fine.error(); });
    CHECK(aborted(e));
    CHECK(e.err == "ethos: Result::error() called on a value\n");
    const Status success;
    e = in_child([&] { (void)success.error(); });
    CHECK(aborted(e));
    CHECK(e.err == "ethos: Status::error() called on a success\n");
    // What is held is given as before.
    CHECK(fine.value() == 7);
    CHECK(failed.error().message == "the policy has no input `remider`");
    e = in_child([&] { (void)fine.value(); });
    CHECK(WIFEXITED(e.status));
    CHECK(e.err.empty());
}
