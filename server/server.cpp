// One io_context run by a pool of threads. Each connection's handlers run on its own strand, so
// one client is answered strictly in order while clients run in parallel; the acceptors and the
// signals share a control strand. A connection reads again only after it has answered every
// complete line it holds and written the answers: a client that sends faster than it reads is
// slowed down by its socket, never buffered without bound.
#include "server/server.hpp"

#include <fcntl.h>
#include <grp.h>
#include <poll.h>
#include <pthread.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <climits>
#include <atomic>
#include <boost/asio.hpp>
#include <csignal>
#include <cstring>
#include <fmt/format.h>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "grammar/wording.hpp"

namespace ethos::server {

namespace asio = boost::asio;
using asio::ip::tcp;
using unix_socket = asio::local::stream_protocol;

namespace {

constexpr std::size_t read_chunk = 64 * 1024;

// The signals that stop or reload the server, blocked or unblocked in the calling thread (and so in
// the threads it starts from then on).
void mask_signals(int how) {
    sigset_t set;
    sigemptyset(&set);
    for (int s : {SIGTERM, SIGINT, SIGHUP}) sigaddset(&set, s);
    pthread_sigmask(how, &set, nullptr);
}

// A Unix socket's address holds its path in sun_path, 108 bytes with the NUL that ends it: a longer
// path can be neither listened on nor connected to, whatever its folders. Every endpoint of a path
// is made here, so that none throws.
Result<unix_socket::endpoint> unix_endpoint(const std::filesystem::path& path) {
    constexpr std::size_t most = sizeof(sockaddr_un::sun_path) - 1;
    const std::string text = path.string();
    if (text.size() > most)
        return Error{fmt::format("--socket {}: the path is {} bytes; a Unix socket's path can be at most {} bytes (sun_path holds {} with "
                                 "its final NUL): choose a shorter path, or a folder nearer the root",
                                 text, text.size(), most, most + 1)};
    return unix_socket::endpoint(text);
}
constexpr std::size_t lines_per_turn = 16;   // then the strand lets other work in

// The lines of a byte stream, with the limit on a line's length: what every transport shares.
class LineBuffer {
public:
    explicit LineBuffer(std::size_t max_line) : max_line_(max_line) {}

    void append(const char* data, std::size_t n) { bytes_.append(data, n); }

    // Answers up to `most` complete lines into `out`; returns whether complete lines remain.
    bool answer(Session& session, std::string& out, std::size_t most) {
        std::size_t begin = 0, answered = 0;
        while (answered < most) {
            const std::size_t nl = bytes_.find('\n', begin);
            if (nl == std::string::npos) break;
            const std::string_view line(bytes_.data() + begin, nl - begin);
            begin = nl + 1;
            if (discarding_) {   // the tail of a line already refused
                discarding_ = false;
                continue;
            }
            emit(out, session.answer(line));
            ++answered;
        }
        bytes_.erase(0, begin);
        if (discarding_) {
            bytes_.clear();
        } else if (bytes_.size() > max_line_ && bytes_.find('\n') == std::string::npos) {
            // Refused now, not once it ends: a line without end must not fill the memory.
            emit(out, session.too_long());
            bytes_.clear();
            discarding_ = true;
        }
        return bytes_.find('\n') != std::string::npos;
    }

    // At the end of the stream, a last line without its line break is still a request.
    void finish(Session& session, std::string& out) {
        if (!discarding_ && !bytes_.empty()) emit(out, session.answer(bytes_));
        bytes_.clear();
    }

private:
    static void emit(std::string& out, const std::string& answer) {
        if (answer.empty()) return;
        out += answer;
        out += '\n';
    }
    std::size_t max_line_;
    std::string bytes_;
    bool discarding_ = false;
};

class Server;

// What the server can ask of any connection, whatever its socket.
class Peer {
public:
    virtual ~Peer() = default;
    virtual void drain() = 0;   // answer what has arrived, then close
    virtual void abort() = 0;   // close now: the drain's deadline has passed
};

// How long a drain waits for clients to take their answers (a client that never reads would
// otherwise hold the server up for ever).
constexpr auto drain_deadline = std::chrono::seconds(10);

class Server {
public:
    Server(const Service& service, const Options& options)
        : service_(service), options_(options), control_(asio::make_strand(io_)), signals_(control_) {}
    ~Server() {
        for (int fd : wake_)
            if (fd >= 0) ::close(fd);
        for (int fd : give_up_)
            if (fd >= 0) ::close(fd);
    }
    Server(const Server&) = delete;
    Server& operator=(const Server&) = delete;

    Status run() {
        // A client that disconnects must not kill the server when it is answered.
        std::signal(SIGPIPE, SIG_IGN);
        signals_.add(SIGINT);
        signals_.add(SIGTERM);
        signals_.add(SIGHUP);
        // Taken by signals_ from now on: one sent since hold_signals() is delivered now, to it.
        mask_signals(SIG_UNBLOCK);
        if (::pipe2(wake_, O_CLOEXEC) != 0 || ::pipe2(give_up_, O_CLOEXEC) != 0)
            return Error{fmt::format("cannot create a pipe: {}", std::strerror(errno))};
        wait_for_signal();
        if (options_.socket)
            if (Status s = open_unix(*options_.socket); !s) return s;
        if (options_.tcp_port)
            if (Status s = open_tcp(*options_.tcp_port); !s) {
                remove_socket_file();
                return s;
            }
        for (const std::string& l : options_.banner) options_.log(l);
        for (const std::string& l : listening_) options_.log(l);
        const bool stdio = !options_.socket && !options_.tcp_port;
        std::thread stdio_thread;
        if (stdio) stdio_thread = std::thread([this] { serve_stdio(); });
        options_.log(stdio ? "ready: one request per line on stdin, answers on stdout" : "ready");

        std::size_t threads = options_.threads ? options_.threads : std::max(1u, std::thread::hardware_concurrency());
        std::vector<std::thread> pool;
        for (std::size_t i = 1; i < threads; ++i) pool.emplace_back([this] { io_.run(); });
        io_.run();
        for (std::thread& t : pool) t.join();
        if (stdio_thread.joinable()) stdio_thread.join();
        // The last thread: a SIGTERM from now on (a second one, sent during the drain) must not end
        // the process by its default action once signals_ gives the signals back, on its way out.
        mask_signals(SIG_BLOCK);
        remove_socket_file();
        options_.log("stopped");
        return {};
    }

    const Service& service() const { return service_; }
    bool draining() const { return draining_; }
    std::size_t max_line() const { return service_.options().max_line_bytes; }

    void enrol(const std::shared_ptr<Peer>& peer) {
        std::lock_guard lock(mutex_);
        std::erase_if(peers_, [](const std::weak_ptr<Peer>& p) { return p.expired(); });
        peers_.push_back(peer);
    }
    void connected() { ++clients_; }
    std::size_t next_unix_client() { return ++unix_clients_; }
    void disconnected() {
        if (--clients_ == 0 && draining_) asio::post(control_, [this] { drain_timer_.cancel(); });
    }
    const Options& options() const { return options_; }

    // Ends the stdio transport or the listeners, from any thread.
    void stop() {
        asio::post(control_, [this] { begin_drain(); });
    }

private:
    void remove_socket_file() {
        if (!unix_path_) return;
        std::error_code ec;
        std::filesystem::remove(*unix_path_, ec);
        unix_path_.reset();
    }

    void wait_for_signal() {
        signals_.async_wait([this](const boost::system::error_code& ec, int signal) {
            // Cancelled by the drain; or a signal that arrived before the drain began and is handled
            // after it (its handler was already queued on the strand, past the drain's cancel): it must
            // not wait again, or the io_context would have work for ever and the server never exit.
            // A signal during the drain stays with signals_, unhandled: it neither reloads nor cuts the
            // drain short.
            if (ec || draining_) return;
            if (signal == SIGHUP) {
                reload();
                wait_for_signal();
                return;
            }
            options_.log(fmt::format("{}: draining", signal == SIGTERM ? "SIGTERM" : "SIGINT"));
            begin_drain();
        });
    }

    // Logged by the service's on_reload, as the method's reloads are.
    void reload() { [[maybe_unused]] const auto reloaded = service_.reload("SIGHUP"); }

    // On the control strand: no new connection or request; every peer finishes what it holds.
    void begin_drain() {
        if (draining_.exchange(true)) return;
        boost::system::error_code ignored;
        if (unix_acceptor_) unix_acceptor_->close(ignored);
        if (tcp_acceptor_) tcp_acceptor_->close(ignored);
        signals_.cancel(ignored);
        const char byte = 1;
        [[maybe_unused]] const auto n = ::write(wake_[1], &byte, 1);
        {
            std::lock_guard lock(mutex_);
            for (const std::weak_ptr<Peer>& p : peers_)
                if (auto peer = p.lock()) peer->drain();
        }
        drain_timer_.expires_after(drain_deadline);
        drain_timer_.async_wait([this](const boost::system::error_code& ec) {
            if (ec) return;   // every client took its answers
            const std::size_t late = clients_.load();
            options_.log(fmt::format("draining: {} had not taken {} answers after {} s; closed", plural(late, "client"), late == 1 ? "its" : "their",
                                     std::chrono::duration_cast<std::chrono::seconds>(drain_deadline).count()));
            {
                std::lock_guard lock(mutex_);
                for (const std::weak_ptr<Peer>& p : peers_)
                    if (auto peer = p.lock()) peer->abort();
            }
            const char byte = 1;   // and the stdio thread, which may wait on a stdout that nobody reads
            [[maybe_unused]] const auto n = ::write(give_up_[1], &byte, 1);
        });
        if (clients_ == 0) drain_timer_.cancel();
    }

    Status open_unix(const std::filesystem::path& path);
    Status open_tcp(std::uint16_t port);
    template <typename Acceptor>
    void accept(Acceptor& acceptor);
    void serve_stdio();

    Service service_;
    Options options_;
    asio::io_context io_;
    asio::strand<asio::io_context::executor_type> control_;
    asio::signal_set signals_;
    asio::steady_timer drain_timer_{control_};
    std::optional<unix_socket::acceptor> unix_acceptor_;
    std::optional<tcp::acceptor> tcp_acceptor_;
    std::optional<std::filesystem::path> unix_path_;   // created here, removed at the end
    std::vector<std::string> listening_;               // logged once every listener is open
    std::atomic<bool> draining_{false};
    std::atomic<std::size_t> clients_{0};
    std::atomic<std::size_t> unix_clients_{0};         // connections to the Unix socket so far: unix#1, unix#2, …
    std::mutex mutex_;                                 // guards peers_
    std::vector<std::weak_ptr<Peer>> peers_;
    int wake_[2] = {-1, -1};                           // wakes the stdio thread for the drain
    int give_up_[2] = {-1, -1};                        // tells it the drain's deadline has passed
};

template <typename Socket>
class Connection : public Peer, public std::enable_shared_from_this<Connection<Socket>> {
public:
    Connection(Server& server, Socket socket, std::string client)
        : server_(server), socket_(std::move(socket)), session_(server.service(), std::move(client)), lines_(server.max_line()) {
        server_.connected();
    }
    ~Connection() override { server_.disconnected(); }

    void start() { read(); }

    void drain() override {
        asio::post(socket_.get_executor(), [self = this->shared_from_this()] {
            boost::system::error_code ignored;
            if (self->reading_) self->socket_.cancel(ignored);   // what it has answered is written already
        });
    }

    void abort() override {
        asio::post(socket_.get_executor(), [self = this->shared_from_this()] { self->close(); });
    }

private:
    void read() {
        if (server_.draining()) return read_what_has_arrived();
        reading_ = true;
        socket_.async_read_some(asio::buffer(chunk_), [self = this->shared_from_this()](const boost::system::error_code& ec, std::size_t n) {
            self->reading_ = false;
            if (ec == asio::error::operation_aborted && self->server_.draining()) return self->read_what_has_arrived();
            self->lines_.append(self->chunk_.data(), n);
            if (ec) {
                // The client has closed its side (its last line may lack its break), or the drain
                // cancelled the read: answer what is complete, then close.
                if (ec == asio::error::eof) self->lines_.finish(self->session_, self->out_);
                self->closing_ = true;
            }
            self->work();
        });
    }

    // Draining: the requests already received (in the socket's buffer) are answered too; then the
    // connection closes, and a line still arriving is not a request any more.
    void read_what_has_arrived() {
        boost::system::error_code ec;
        const std::size_t ready = socket_.available(ec);
        if (ec || ready == 0 || !socket_.is_open()) return close();
        const std::size_t n = socket_.read_some(asio::buffer(chunk_.data(), std::min(ready, chunk_.size())), ec);
        lines_.append(chunk_.data(), n);
        if (ec) closing_ = true;
        work();
    }

    void work() {
        const bool more = lines_.answer(session_, out_, lines_per_turn);
        if (!out_.empty()) return write(more);
        if (more) return asio::post(socket_.get_executor(), [self = this->shared_from_this()] { self->work(); });
        if (closing_) return close();
        read();
    }

    void write(bool more) {
        asio::async_write(socket_, asio::buffer(out_), [self = this->shared_from_this(), more](const boost::system::error_code& ec, std::size_t) {
            self->out_.clear();
            if (ec) return self->close();   // the client went away; its answers go nowhere
            if (more) return self->work();
            if (self->closing_) return self->close();
            self->read();
        });
    }

    void close() {
        boost::system::error_code ignored;
        socket_.shutdown(Socket::shutdown_both, ignored);
        socket_.close(ignored);
    }

    Server& server_;
    Socket socket_;
    Session session_;
    LineBuffer lines_;
    std::string out_;
    std::array<char, read_chunk> chunk_{};
    bool reading_ = false;
    bool closing_ = false;
};

// What the decision log calls a client: `unix#3` (the third connection to the socket), or
// `tcp:127.0.0.1:50312` (its address and port).
std::string client_name(Server& server, const unix_socket::socket&) { return fmt::format("unix#{}", server.next_unix_client()); }
std::string client_name(Server&, const tcp::socket& socket) {
    boost::system::error_code ec;
    const tcp::endpoint peer = socket.remote_endpoint(ec);
    return ec ? std::string("tcp") : fmt::format("tcp:{}:{}", peer.address().to_string(), peer.port());
}

template <typename Acceptor>
void Server::accept(Acceptor& acceptor) {
    using Socket = typename Acceptor::protocol_type::socket;
    acceptor.async_accept(asio::make_strand(io_), [this, &acceptor](const boost::system::error_code& ec, Socket socket) {
        if (draining_ || !acceptor.is_open()) return;
        if (!ec) {
            if (clients_ >= options_.max_clients) {
                // Told why, then closed; the line is small enough for the socket's buffer.
                const std::string line = Service::error_line(RpcError::too_many_clients,
                                                             fmt::format("the server has {}, its limit (--max-clients); try again later",
                                                                         plural(options_.max_clients, "client"))) + "\n";
                boost::system::error_code ignored;
                asio::write(socket, asio::buffer(line), ignored);
                socket.close(ignored);
            } else {
                auto connection = std::make_shared<Connection<Socket>>(*this, std::move(socket), client_name(*this, socket));
                enrol(connection);
                connection->start();
            }
        } else if (ec == asio::error::operation_aborted) {
            return;
        }
        // EMFILE and its kind: the listener goes on, or it would stop serving everyone.
        accept(acceptor);
    });
}

Status Server::open_unix(const std::filesystem::path& path) {
    namespace fs = std::filesystem;
    const auto endpoint = unix_endpoint(path);
    if (!endpoint) return Status(endpoint.error());
    std::error_code ec;
    const fs::file_status st = fs::symlink_status(path, ec);
    if (fs::exists(st)) {
        if (!fs::is_socket(st)) return Error{fmt::format("--socket {}: it exists and is not a socket; not replacing it", path.string())};
        // A socket left by a server that died is replaced; one that answers is another server's.
        unix_socket::socket probe(io_);
        boost::system::error_code refused;
        probe.connect(endpoint.value(), refused);
        if (!refused) return Error{fmt::format("--socket {}: another server is listening on it", path.string())};
        fs::remove(path, ec);
    }
    boost::system::error_code error;
    unix_acceptor_.emplace(control_);
    unix_acceptor_->open(unix_socket(), error);
    // bind() creates the file with 0777 less the umask. The umask is the process's, but only this
    // thread runs yet (the pool and the stdio thread start after the listeners). The file is
    // created with the mode asked, or, when it is to change group, with the owner's part of it
    // only, then given to the group, then its mode: it never has more permissions than asked.
    const mode_t umask_was = ::umask(0777);
    const mode_t mode = options_.socket_mode.value_or(0777 & ~umask_was);
    const mode_t first = options_.socket_group ? (mode & 0700) : mode;
    ::umask(0777 & ~first);
    if (!error) unix_acceptor_->bind(endpoint.value(), error);
    ::umask(umask_was);
    if (error) return Error{fmt::format("--socket {}: cannot listen: {}", path.string(), error.message())};
    unix_path_ = path;
    if (options_.socket_group) {
        if (::chown(path.c_str(), static_cast<uid_t>(-1), *options_.socket_group) != 0) {
            const int e = errno;
            remove_socket_file();
            return Error{fmt::format("--socket-group {}: cannot give {} to the group: {}", options_.socket_group_name, path.string(), std::strerror(e))};
        }
        if (first != mode && ::chmod(path.c_str(), mode) != 0) {
            const int e = errno;
            remove_socket_file();
            return Error{fmt::format("--socket-mode {:04o}: cannot set the mode of {}: {}", mode, path.string(), std::strerror(e))};
        }
    }
    unix_acceptor_->listen(asio::socket_base::max_listen_connections, error);
    if (error) {
        remove_socket_file();
        return Error{fmt::format("--socket {}: cannot listen: {}", path.string(), error.message())};
    }
    listening_.push_back(fmt::format("listening on unix:{}", path.string()));
    accept(*unix_acceptor_);
    return {};
}

Status Server::open_tcp(std::uint16_t port) {
    boost::system::error_code error;
    tcp_acceptor_.emplace(control_);
    const tcp::endpoint at(asio::ip::address_v4::loopback(), port);
    tcp_acceptor_->open(at.protocol(), error);
    if (!error) tcp_acceptor_->set_option(asio::socket_base::reuse_address(true), error);
    if (!error) tcp_acceptor_->bind(at, error);
    if (!error) tcp_acceptor_->listen(asio::socket_base::max_listen_connections, error);
    if (error) return Error{fmt::format("--tcp {}: cannot listen on 127.0.0.1:{}: {}", port, port, error.message())};
    listening_.push_back(fmt::format("listening on tcp:127.0.0.1:{}", tcp_acceptor_->local_endpoint().port()));
    accept(*tcp_acceptor_);
    return {};
}

// Blocking reads on a thread of its own: stdin may be a file, which epoll cannot watch. poll()
// on stdin and the wake pipe lets the drain interrupt a read that waits. The stdio transport is
// a client like a socket's: the drain waits for it as long as for them (drain_deadline), and no
// longer, be it writing to a stdout that nobody reads or reading a stdin that never stops.
void Server::serve_stdio() {
    connected();
    struct Gone {
        Server& server;
        ~Gone() { server.disconnected(); }
    } gone{*this};
    Session session(service_, "stdio");
    LineBuffer lines(max_line());
    std::string out;
    std::array<char, read_chunk> chunk{};
    // Written only once poll says stdout takes more, PIPE_BUF bytes at a time (which a pipe that
    // polls writable takes without blocking): a reader that never reads cannot hold the thread
    // past the drain's deadline.
    auto flush = [&] {
        std::size_t done = 0;
        while (done < out.size()) {
            pollfd fds[2] = {{STDOUT_FILENO, POLLOUT, 0}, {give_up_[0], POLLIN, 0}};
            if (::poll(fds, 2, -1) < 0) {
                if (errno == EINTR) continue;
                return false;
            }
            if (fds[1].revents) return false;   // the deadline has passed
            if (fds[0].revents & (POLLERR | POLLHUP | POLLNVAL)) return false;   // the reader is gone
            const ssize_t n = ::write(STDOUT_FILENO, out.data() + done, std::min<std::size_t>(out.size() - done, PIPE_BUF));
            if (n < 0 && (errno == EINTR || errno == EAGAIN)) continue;
            if (n <= 0) return false;
            done += static_cast<std::size_t>(n);
        }
        out.clear();
        return true;
    };
    for (;;) {
        pollfd fds[3] = {{STDIN_FILENO, POLLIN, 0}, {wake_[0], POLLIN, 0}, {give_up_[0], POLLIN, 0}};
        if (::poll(fds, 3, -1) < 0) {
            if (errno == EINTR) continue;
            break;
        }
        if (fds[2].revents) break;   // the drain's deadline has passed
        // Draining: what has arrived on stdin is still answered; then it stops.
        if (fds[1].revents) {
            pollfd in = {STDIN_FILENO, POLLIN, 0};
            if (::poll(&in, 1, 0) <= 0 || !(in.revents & (POLLIN | POLLHUP))) break;
        }
        const ssize_t n = ::read(STDIN_FILENO, chunk.data(), chunk.size());
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) {
            lines.finish(session, out);
            flush();
            break;
        }
        lines.append(chunk.data(), static_cast<std::size_t>(n));
        bool more = true;
        while (more) {
            more = lines.answer(session, out, lines_per_turn);
            if (!flush()) return stop();
        }
    }
    stop();
}

}  // namespace

void hold_signals() { mask_signals(SIG_BLOCK); }

std::vector<std::string> reload_lines(const ReloadReport& r) {
    std::vector<std::string> out;
    const std::string how = r.client.empty() ? r.how : fmt::format("{} from {}", r.how, r.client);
    for (std::size_t i = 0; i < r.after.size(); ++i) {
        const ServedPolicy& now = r.after[i];
        const std::string old = i < r.before.size() ? r.before[i].digest : std::string("none");
        out.push_back(r.ok ? fmt::format("reload by {}: ok: {} {} -> {} ({})", how, now.name, old, now.digest, now.file)
                           : fmt::format("reload by {}: failed: {} {} stays ({})", how, now.name, now.digest, now.file));
    }
    for (const ServedPolicy& p : r.after)
        if (!p.renamed_from.empty()) out.push_back(fmt::format("reload by {}: warning: {}", how, renamed_warning(p)));
    if (!r.ok) {
        std::string text;
        for (const Problem& p : r.problems) text += p.text;
        if (r.unlisted > 0) text += fmt::format("{} more not shown\n", plural(r.unlisted, "problem"));
        std::size_t begin = 0;
        while (begin < text.size()) {
            std::size_t end = text.find('\n', begin);
            if (end == std::string::npos) end = text.size();
            out.push_back("  " + text.substr(begin, end - begin));
            begin = end + 1;
        }
    }
    return out;
}

Status serve(const Service& service, const Options& options) {
    Server server(service, options);
    return server.run();
}

}  // namespace ethos::server
