#include "apps/sweep/sweep_runner.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>
#include <thread>

#include "apps/sweep/point_files.hpp"
#include "apps/sweep/sweep_index.hpp"
#include "apps/sweep/work_queue.hpp"
#include "core/errors.hpp"
#include "rheometer/run_cost.hpp"
#include "rheometer/run_file.hpp"
#include "rheometer/shear_run.hpp"

namespace granrheo::apps {
namespace {

namespace fs = std::filesystem;

volatile std::sig_atomic_t g_interrupt = 0;
void on_signal(int sig) { g_interrupt = sig; }

std::string clock_text(double seconds) {
  const long t = std::lround(std::max(seconds, 0.0));
  std::ostringstream s;
  s << t / 3600 << ':' << std::setw(2) << std::setfill('0') << (t / 60) % 60 << ':' << std::setw(2) << t % 60;
  return s.str();
}

std::string self_executable() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw InputError("granrheo sweep: cannot find its own executable (/proc/self/exe): " + ec.message());
  return p.string();
}

/// The last line of the log that granrheo wrote about the failure.
std::string failure_from_log(const std::string& log, int status) {
  std::ifstream in(log);
  std::string line, last, any;
  while (std::getline(in, line)) {
    if (line.rfind("granrheo", 0) == 0) last = line;
    if (!line.empty()) any = line;
  }
  std::ostringstream m;
  if (WIFSIGNALED(status)) m << "killed by signal " << WTERMSIG(status) << " (" << strsignal(WTERMSIG(status)) << ")";
  else m << "exit status " << WEXITSTATUS(status);
  const std::string& text = last.empty() ? any : last;
  if (!text.empty()) m << ": " << text;
  return m.str();
}

/// Cores on this node for this process: all of them, shared among the ranks mpirun put here.
int node_cores() {
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  int local = 1;
  if (const char* s = std::getenv("OMPI_COMM_WORLD_LOCAL_SIZE")) local = std::max(1, std::atoi(s));
  return std::max(1, cores / local);
}

struct Slot {
  int unit = -1;
  std::size_t position = 0;  ///< index in the unit's chain
  pid_t pid = -1;
  int point = -1;
  std::chrono::steady_clock::time_point start;
};

class SweepRun {
 public:
  SweepRun(const SweepSpec& spec, const SweepOptions& opt, std::ostream& out, WorkQueue& queue)
      : spec_(spec), opt_(opt), out_(out), queue_(queue), files_(spec.output) {}

  int run() {
    scenes_ = check_points(spec_);  // every rank: the same scenes, the same verdict
    int ok = 1;
    std::string why;
    if (queue_.rank() == 0 && !opt_.estimate_only) {
      try {
        prepare_folder();
      } catch (const InputError& e) {
        ok = 0;
        why = e.what();
      }
    }
    if (queue_.broadcast(ok) == 0) {
      if (queue_.rank() == 0) throw InputError(why);
      return 2;
    }
    const int cores = node_cores();
    jobs_ = opt_.jobs > 0 ? opt_.jobs : (queue_.size() > 1 ? 1 : cores);
    threads_ = opt_.threads > 0 ? opt_.threads : std::max(1, cores / jobs_);
    select_units();
    if (queue_.rank() == 0) print_plan();
    if (opt_.estimate_only) return 0;

    exe_ = opt_.executable.empty() ? self_executable() : opt_.executable;
    install_signal_handlers();
    start_ = std::chrono::steady_clock::now();
    loop();
    queue_.finish();
    if (queue_.rank() != 0) return interrupted_exit();
    const IndexCounts c = write_sweep_index(spec_);
    out_ << "sweep: " << c.done << " done, " << c.failed << " failed, " << c.pending << " not run; wall "
         << clock_text(elapsed()) << "; index " << (fs::path(spec_.output) / "index.csv").string() << " and index.h5\n";
    if (g_interrupt) return interrupted_exit();
    return failed_here_ > 0 ? 4 : 0;
  }

 private:
  void prepare_folder() {
    std::error_code ec;
    fs::create_directories(files_.folder(), ec);
    const std::string probe = files_.folder() + "/.write-test-" + std::to_string(getpid());
    std::ofstream test(probe);
    const bool writable = !ec && static_cast<bool>(test);
    test.close();
    fs::remove(probe, ec);
    if (!writable)
      throw InputError(spec_.source + ": output folder \"" + spec_.output +
                       "\" cannot be written: allowed a folder this user can create and write");
  }

  bool in_shard(std::size_t unit) const {
    return opt_.shard == 0 || static_cast<int>(unit % static_cast<std::size_t>(opt_.shards)) == opt_.shard - 1;
  }
  bool finished(int k) const {
    const PointStatus s = files_.status(spec_.points[static_cast<std::size_t>(k)].name);
    return s == PointStatus::done || (s == PointStatus::failed && !opt_.retry_failed);
  }

  void select_units() {
    std::vector<int> todo;
    std::vector<double> unit_cost(spec_.units.size(), 0.0);  // [s] estimated CPU of each unit's points to run
    std::vector<double> unit_wall(spec_.units.size(), 0.0);  // [s] and their wall, one after another
    for (std::size_t u = 0; u < spec_.units.size(); ++u) {
      if (!in_shard(u)) continue;
      shard_points_ += static_cast<int>(spec_.units[u].size());
      bool pending = false;
      for (int k : spec_.units[u]) {
        if (finished(k)) continue;
        pending = true;
        const SweepPoint& p = spec_.points[static_cast<std::size_t>(k)];
        const bool chained = p.previous >= 0;
        rheometer::Scene scene = scenes_[static_cast<std::size_t>(k)];
        scene.threads = threads_;
        const rheometer::CostEstimate e = rheometer::estimate_cost(scene, calibration_, chained);
        estimate_[k] = e.cpu_seconds;
        for (const std::string& note : e.notes) {
          auto seen = std::find_if(notes_.begin(), notes_.end(), [&](const auto& n) { return n.first == note; });
          if (seen == notes_.end()) notes_.emplace_back(note, 1);
          else ++seen->second;
        }
        unit_cost[u] += e.cpu_seconds;
        remaining_ += e.cpu_seconds;
        particle_steps_ += e.work.particle_steps();  // 0 for the rigid engine: it counts no steps
        unit_wall[u] += e.wall_seconds;
        ++to_run_;
      }
      if (pending) todo.push_back(static_cast<int>(u));
    }
    // Costliest units first (the LPT rule): the long ones start while short ones fill the other
    // workers, so the sweep ends on a short unit instead of idling behind a long one. Equal
    // costs keep the sweep's order; the results do not depend on it.
    std::stable_sort(todo.begin(), todo.end(), [&](int a, int b) {
      return unit_cost[static_cast<std::size_t>(a)] > unit_cost[static_cast<std::size_t>(b)];
    });
    queue_.set_units(todo);
    for (int u : todo) todo_wall_.push_back(unit_wall[static_cast<std::size_t>(u)]);
  }

  // [s] Estimated wall time of the units to run: the points of a unit (a chain) run one after
  // another, the units jobs at a time on each rank, costliest first; each goes to the worker
  // that frees first (the queue's order). At least the longest unit, at least the sum over
  // the workers.
  double estimated_wall() const {
    const std::size_t workers = static_cast<std::size_t>(jobs_) * static_cast<std::size_t>(queue_.size());
    std::vector<double> busy(std::max<std::size_t>(1, workers), 0.0);
    for (double w : todo_wall_) *std::min_element(busy.begin(), busy.end()) += w;
    return *std::max_element(busy.begin(), busy.end());
  }

  void print_plan() {
    int done = 0, failed = 0;
    for (const auto& p : spec_.points) {
      const PointStatus s = files_.status(p.name);
      done += s == PointStatus::done;
      failed += s == PointStatus::failed;
    }
    const double wall = estimated_wall();
    out_ << std::setprecision(3) << "sweep " << spec_.source << ": " << spec_.points.size() << " points in "
         << spec_.units.size() << " units (" << done << " done, " << failed << " failed before)";
    if (opt_.shard > 0) out_ << "; shard " << opt_.shard << "/" << opt_.shards << " holds " << shard_points_;
    out_ << "; " << to_run_ << " to run\n"
         << "cost estimate: CPU " << clock_text(remaining_) << ", about " << clock_text(wall) << " wall with "
         << jobs_ << " point(s) at once x " << threads_ << " thread(s)"
         << (queue_.size() > 1 ? " on each of " + std::to_string(queue_.size()) + " ranks" : "") << "; "
         << (calibration_.measured ? "calibrated on " + calibration_.machine + " (" + calibration_.date + ")"
                                   : "uncalibrated: the development machine's throughput (granrheo bench --calibrate)")
         << "\n";
    // What the estimate leaves out, as for a single run: the notes of the most points first.
    std::vector<std::pair<std::string, int>> notes = notes_;
    std::stable_sort(notes.begin(), notes.end(), [](const auto& a, const auto& b) { return a.second > b.second; });
    constexpr std::size_t shown = 3;
    for (std::size_t k = 0; k < std::min(shown, notes.size()); ++k)
      out_ << "  (" << notes[k].second << (notes[k].second == 1 ? " point: " : " points: ") << notes[k].first << ")\n";
    if (notes.size() > shown) out_ << "  (and " << notes.size() - shown << " other notes)\n";
    out_ << rheometer::estimate_line(particle_steps_, wall, remaining_) << "\n"
         << "output: " << spec_.output << "\n"
         << std::flush;
  }

  void install_signal_handlers() {
    g_interrupt = 0;  // an earlier sweep's (the Python API runs several in one process)
    struct sigaction sa {};
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
  }

  double elapsed() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

  int interrupted_exit() const { return g_interrupt ? 128 + g_interrupt : 0; }

  /// Starts the next unfinished point of the slot's unit; false when the unit is done.
  bool start_next(Slot& s) {
    const auto& chain = spec_.units[static_cast<std::size_t>(s.unit)];
    while (s.position < chain.size() && finished(chain[s.position])) ++s.position;
    if (s.position >= chain.size()) return false;
    s.point = chain[s.position];
    const SweepPoint& p = spec_.points[static_cast<std::size_t>(s.point)];
    files_.clear_failure(p.name);
    std::string start_from;
    if (p.previous >= 0) {
      const std::string prev = spec_.points[static_cast<std::size_t>(p.previous)].name;
      if (files_.status(prev) == PointStatus::done) start_from = fs::absolute(files_.result(prev)).string();
    }
    std::vector<std::string> args = {exe_, "run", spec_.scene, "--quiet"};
    // A point stopped with the sweep (SIGTERM) or killed left its checkpoint: go on from it.
    std::error_code ec;
    if (fs::exists(rheometer::checkpoint_path_for(files_.result(p.name)), ec)) args.push_back("--resume");
    for (const auto& o : point_overrides(spec_, s.point, files_.result(p.name), start_from)) {
      args.push_back("--set");
      args.push_back(o);
    }
    args.push_back("--set");
    args.push_back("threads=" + std::to_string(threads_));
    s.pid = launch(args, files_.log(p.name));
    s.start = std::chrono::steady_clock::now();
    return true;
  }

  pid_t launch(const std::vector<std::string>& args, const std::string& log) {
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    const std::string parent = std::to_string(getpid());
    // SIGINT and SIGTERM are blocked across the fork and stay blocked in the point until it
    // has installed its handlers (catch_interrupts), so that a point stopped as it starts
    // still stops cleanly, with its checkpoint: held, not lost.
    sigset_t stop, before;
    sigemptyset(&stop);
    sigaddset(&stop, SIGINT);
    sigaddset(&stop, SIGTERM);
    sigprocmask(SIG_BLOCK, &stop, &before);
    const pid_t pid = fork();
    if (pid == 0) {
      const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (fd >= 0) {
        dup2(fd, 1);
        dup2(fd, 2);
        close(fd);
      }
      setenv("GRANRHEO_PARENT_PID", parent.c_str(), 1);
      signal(SIGINT, SIG_DFL);
      signal(SIGTERM, SIG_DFL);
      execv(argv[0], argv.data());
      _exit(127);
    }
    const int fork_error = errno;
    sigprocmask(SIG_SETMASK, &before, nullptr);  // a signal held meanwhile reaches the sweep now
    if (pid < 0) throw SimulationError(std::string("granrheo sweep: fork failed: ") + std::strerror(fork_error));
    return pid;
  }

  void report(const Slot& s, int status) {
    const SweepPoint& p = spec_.points[static_cast<std::size_t>(s.point)];
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - s.start).count();
    ++finished_here_;
    done_estimate_ += estimate_[s.point];
    remaining_ -= estimate_[s.point];
    std::ostringstream line;
    line << std::setprecision(4) << "[";
    if (queue_.size() > 1) line << "rank " << queue_.rank() << ": " << finished_here_ << " done here";
    else line << finished_here_ << "/" << to_run_;
    line << "] " << p.name;
    if (status == 0 && files_.status(p.name) == PointStatus::done) {
      line << " done in " << clock_text(wall);
      try {
        const rheometer::RunRecord r = rheometer::read_run_file(files_.result(p.name));
        for (const char* name : {"mu", "volume_fraction", "inertial_number", "pressure", "pressure_rescaled"})
          for (const auto& v : r.results)
            if (v.name == name) line << "  " << name << " = " << v.mean << " +- " << std::setprecision(2) << v.error << std::setprecision(4);
      } catch (const InputError& e) {
        line << " (result unreadable: " << e.what() << ")";
      }
    } else {
      const std::string why = failure_from_log(files_.log(p.name), status);
      if (!g_interrupt) {
        files_.record_failure(p.name, why);
        ++failed_here_;
        line << " FAILED after " << clock_text(wall) << ": " << why;
      } else {
        line << " interrupted";
      }
    }
    // Ranks share what remains; each extrapolates from its own pace.
    const double eta = done_estimate_ > 0.0 ? elapsed() * remaining_ / queue_.size() / done_estimate_ : 0.0;
    line << "  | elapsed " << clock_text(elapsed()) << ", ETA " << clock_text(eta);
    out_ << line.str() << std::endl;
  }

  void loop() {
    std::vector<Slot> slots;
    bool exhausted = false;
    bool stopping = false;
    for (;;) {
      // Reap the points that ended; continue their units.
      for (auto it = slots.begin(); it != slots.end();) {
        int status = 0;
        const pid_t r = waitpid(it->pid, &status, WNOHANG);
        if (r == it->pid) {
          report(*it, status);
          ++it->position;
          if (!stopping && start_next(*it)) {
            ++it;
          } else {
            it = slots.erase(it);
          }
        } else {
          ++it;
        }
      }
      queue_.serve();
      if (g_interrupt && !stopping) {
        stopping = true;
        for (const auto& s : slots) kill(s.pid, SIGTERM);
        out_ << "sweep: interrupted (signal " << g_interrupt << "): stopping the running points; "
             << "run the same command again to continue\n" << std::flush;
      }
      while (!stopping && !exhausted && static_cast<int>(slots.size()) < jobs_) {
        const auto unit = queue_.next();
        if (!unit) {
          exhausted = true;
          break;
        }
        Slot s;
        s.unit = *unit;
        if (start_next(s)) slots.push_back(s);
      }
      if (slots.empty() && (exhausted || stopping)) return;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }

  const SweepSpec& spec_;
  const SweepOptions& opt_;
  std::ostream& out_;
  WorkQueue& queue_;
  PointFiles files_;
  std::vector<rheometer::Scene> scenes_;
  std::map<int, double> estimate_;  ///< [s] estimated CPU of each point to run here
  std::vector<std::pair<std::string, int>> notes_;  ///< the estimates' notes and how many points each concerns
  double remaining_ = 0.0, done_estimate_ = 0.0;  ///< [s] estimated CPU
  double particle_steps_ = 0.0;  ///< to run here
  std::vector<double> todo_wall_;  ///< [s] estimated wall of each unit to run, in the queue's order
  rheometer::ThroughputCalibration calibration_ = rheometer::load_calibration(rheometer::calibration_path());
  int to_run_ = 0, shard_points_ = 0, finished_here_ = 0, failed_here_ = 0, jobs_ = 1, threads_ = 1;
  std::string exe_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace

int run_sweep(const SweepSpec& spec, const SweepOptions& options, std::ostream& out) {
  if (options.shard != 0 && (options.shards < 1 || options.shard < 1 || options.shard > options.shards))
    throw InputError("--shard " + std::to_string(options.shard) + "/" + std::to_string(options.shards) +
                     " is invalid: allowed K/N with 1 <= K <= N");
  WorkQueue queue;
  SweepRun run(spec, options, out, queue);
  return run.run();
}

}  // namespace granrheo::apps
