// `lyapkit serve` as a child process, for the explorer's tests and benchmark: started on a free
// port (--port 0, the port read from its first stdout line), stopped (by its pid, SIGTERM) when
// the handle goes.
#pragma once

#include <httplib.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <string>
#include <vector>

namespace lyapkit::explorer {

class ServeProcess {
 public:
  // Starts `LYAPKIT serve --port 0 EXTRA...` (LYAPKIT the program's path) with the environment
  // variables `env` ("NAME=VALUE") set; port() is 0 if it did not come up.
  explicit ServeProcess(const std::string& lyapkit, const std::vector<std::string>& extra = {},
                        const std::vector<std::string>& env = {}) {
    // Built before fork(): the child only execs.
    std::vector<std::string> args = {lyapkit, "serve", "--port", "0"};
    args.insert(args.end(), extra.begin(), extra.end());
    std::vector<std::string> environment = env;
    for (char** e = environ; *e != nullptr; ++e) {
      const std::string variable = *e;
      const std::string name = variable.substr(0, variable.find('=') + 1);
      bool replaced = false;
      for (const std::string& given : env) replaced = replaced || given.rfind(name, 0) == 0;
      if (!replaced) environment.push_back(variable);
    }
    std::vector<char*> argv, envp;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    for (auto& v : environment) envp.push_back(v.data());
    envp.push_back(nullptr);
    int fds[2];
    if (::pipe(fds) != 0) return;
    pid_ = ::fork();
    if (pid_ == 0) {
      ::dup2(fds[1], 1);
      ::close(fds[0]);
      ::close(fds[1]);
      ::execve(lyapkit.c_str(), argv.data(), envp.data());
      std::_Exit(127);
    }
    ::close(fds[1]);
    FILE* out = ::fdopen(fds[0], "r");
    char line[256] = {0};
    if (std::fgets(line, sizeof line, out) != nullptr) {
      const std::string text = line;  // "lyapkit serve: http://127.0.0.1:PORT/\n"
      const auto colon = text.rfind(':');
      if (text.rfind("lyapkit serve: http://", 0) == 0 && colon != std::string::npos)
        port_ = std::stoi(text.substr(colon + 1));
    }
    std::fclose(out);
  }
  ~ServeProcess() {
    if (pid_ > 0) {
      ::kill(pid_, SIGTERM);
      ::waitpid(pid_, nullptr, 0);
    }
  }
  ServeProcess(const ServeProcess&) = delete;
  ServeProcess& operator=(const ServeProcess&) = delete;

  int port() const { return port_; }
  pid_t pid() const { return pid_; }
  // Whether the process is still running (not exited or killed).
  bool alive() const { return pid_ > 0 && ::waitpid(pid_, nullptr, WNOHANG) == 0; }
  httplib::Client client() const {
    httplib::Client c("127.0.0.1", port_);
    c.set_read_timeout(120, 0);
    return c;
  }

 private:
  pid_t pid_ = -1;
  int port_ = 0;
};

}  // namespace lyapkit::explorer
