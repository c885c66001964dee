#pragma once
// Runs the droptort executable as a user would, in a scratch folder per test.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

namespace droptort::test {

struct CliRun {
    int code;  // exit code, or 128 + signal
    std::string out, err;
    double seconds_after_signal;  // run_and_signal*: from the signal to the exit; else 0
};

class CliTest : public ::testing::Test {
protected:
    void SetUp() override {
        dir_ = std::filesystem::temp_directory_path() /
               ("droptort_cli_" + std::to_string(::getpid()) + "_" +
                ::testing::UnitTest::GetInstance()->current_test_info()->name());
        std::filesystem::remove_all(dir_);
        std::filesystem::create_directories(dir_);
    }
    void TearDown() override { std::filesystem::remove_all(dir_); }

    std::string path(const std::string& name) const { return (dir_ / name).string(); }
    void write(const std::string& name, const std::string& text) const { std::ofstream(path(name)) << text; }
    static std::string slurp(const std::string& p) {
        std::ifstream in(p);
        std::stringstream s;
        s << in.rdbuf();
        return s.str();
    }
    static int decode(int status) {
        return WIFEXITED(status) ? WEXITSTATUS(status) : WIFSIGNALED(status) ? 128 + WTERMSIG(status) : -1;
    }
    CliRun run(const std::string& args) const {
        const std::string cmd =
            std::string(DROPTORT_EXE) + " " + args + " >" + path("stdout") + " 2>" + path("stderr");
        const int status = std::system(cmd.c_str());
        return {decode(status), slurp(path("stdout")), slurp(path("stderr")), 0.0};
    }
    // Starts droptort in the background, sends 'sig' after 'after', and waits for it.
    CliRun run_and_signal(const std::string& args, std::chrono::milliseconds after, int sig) const {
        return run_and_signal_when(args, [after, t0 = std::chrono::steady_clock::now()] {
            return std::chrono::steady_clock::now() - t0 >= after;
        }, sig);
    }
    // The number of whole lines in a file (0 if missing).
    static long lines_in(const std::string& p) {
        const std::string s = slurp(p);
        return static_cast<long>(std::count(s.begin(), s.end(), '\n'));
    }
    // Starts droptort in the background, sends 'sig' once ready() holds (polled every 2 ms,
    // at most 30 s), and waits for it.
    template <class Ready>
    CliRun run_and_signal_when(const std::string& args, Ready ready, int sig) const {
        const pid_t pid = ::fork();
        if (pid == 0) {
            const std::string cmd = "exec " + std::string(DROPTORT_EXE) + " " + args + " >" + path("stdout") +
                                    " 2>" + path("stderr");
            ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
            ::_exit(127);
        }
        const auto t0 = std::chrono::steady_clock::now();
        while (!ready() && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(30))
            std::this_thread::sleep_for(std::chrono::milliseconds(2));
        ::kill(pid, sig);
        const auto t_signal = std::chrono::steady_clock::now();
        int status = 0;
        ::waitpid(pid, &status, 0);
        const double after = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_signal).count();
        return {decode(status), slurp(path("stdout")), slurp(path("stderr")), after};
    }
    // Bad input: exit 2, exactly one line on stderr naming 'needle'.
    void expect_one_line_error(const CliRun& r, const std::string& needle) const {
        EXPECT_EQ(r.code, 2) << r.err;
        EXPECT_NE(r.err.find(needle), std::string::npos) << "stderr: " << r.err;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    }

    std::filesystem::path dir_;
};

}  // namespace droptort::test
