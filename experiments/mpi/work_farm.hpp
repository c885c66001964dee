#pragma once
// Work units handed out to MPI ranks as they become free (units differ in cost by 10x or
// more, so a fixed split would leave ranks idle). A unit is bytes in, bytes out: a sweep's
// media indices -> their outcome lines, a comparison's run id -> its checkpoint line, a
// search's candidates -> their evaluations. Every rank, rank 0 included, runs as many units at once as it
// has TBB threads; rank 0 alone submits units and receives every result, so it alone writes.
//
// Protocol (a communicator of the farm's own): rank 0's dispatcher thread sends TASK(id,
// bytes) to a rank with room (a free slot, or a place in its queue), the rank answers
// RESULT(id, bytes) or ERROR(id, message); every rank reports its progress counter (PROGRESS) about once a second; STOP
// ends a rank's service. Waits poll with short sleeps, never spin.
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace droptort {

struct FarmTraffic {
    long tasks = 0, remote_tasks = 0;  // units run, and of them on other ranks
    long messages = 0;                 // MPI messages rank 0 sent and received
    long long bytes = 0;               // their payload bytes
};

// One line on stderr (unless quiet) with a finished farm's traffic, for the cost model.
void report_traffic(const FarmTraffic& t, bool quiet, const char* command);

class WorkFarm {
  public:
    using Task = std::function<std::string(const std::string& unit)>;
    using Done = std::function<void(std::size_t index, std::string result)>;

    // Collective over every rank. 'task' runs one unit (from several threads at once);
    // 'progress' (optional) is this rank's counter that rank 0 sums in remote_progress();
    // 'slots': units a rank runs at once (0: one per TBB thread; 1: units that use every
    // thread themselves, as a time-budgeted search does). 'queued': units kept waiting on
    // another rank per slot beside the running one, so that a slot that frees does not idle
    // while its result travels to rank 0 and a new unit back (1, for many units of
    // milliseconds: a sweep's media; 0 where a queued unit could wait while another rank idles
    // at the end: units of seconds, a comparison's runs, or small batches, a search's). Every
    // caller says which: neither is right by default.
    WorkFarm(Task task, const std::atomic<long>* progress, int slots, int queued);
    ~WorkFarm();  // rank 0: ends every rank's serve()
    WorkFarm(const WorkFarm&) = delete;
    WorkFarm& operator=(const WorkFarm&) = delete;

    // Ranks other than 0: runs the units rank 0 sends until it closes the farm.
    void serve();

    // Rank 0, thread-safe: runs 'units' on any rank; done(i, result) as each finishes (one at
    // a time, in completion order, on some farm thread). Returns when all have finished, or
    // once 'stop' returns true (polled) and the units in flight have: the others are not run.
    // A unit that threw: the others in flight finish, no new one starts, then this throws
    // std::runtime_error with the rank and message.
    void run(const std::vector<std::string>& units, const Done& done,
             const std::function<bool()>& stop = {});

    // Rank 0: the units every rank runs at once, summed (its queues aside).
    int slots() const { return total_slots_; }

    long remote_progress() const {
        return remote_progress_.load();
    }  // other ranks' counters, summed
    FarmTraffic traffic() const;

  private:
    struct Batch;
    struct Job {
        Batch* batch;
        std::size_t index;
        const std::string* unit;
    };
    void dispatch_loop();  // rank 0's communication thread
    void compute_loop();   // runs this rank's slots until closed
    void finish(Batch& b, std::size_t index, std::string result, std::string error);
    void drop_pending(Batch& b);  // with mu_ held
    bool next_local(Job& job);

    Task task_;
    const std::atomic<long>* progress_;
    int rank_ = 0, size_ = 1, slots_ = 1, total_slots_ = 1;
    void* comm_ = nullptr;  // MPI_Comm, kept opaque so this header does not need mpi.h

    mutable std::mutex mu_;
    std::condition_variable cv_;  // local slots wait for units, callers for their batch
    std::deque<Job> pending_;
    bool closing_ = false;
    std::vector<int> free_slots_;          // per rank: units it can take now (slots and queue)
    std::map<std::uint64_t, Job> remote_;  // in flight on other ranks
    std::uint64_t next_id_ = 0;
    std::vector<long> rank_progress_;
    std::atomic<long> remote_progress_{0};
    FarmTraffic traffic_;
    std::thread dispatcher_, compute_;
    // Worker ranks: results waiting to be sent by the serving (main) thread.
    struct Outgoing {
        std::uint64_t id;
        bool error;
        std::string bytes;
    };
    std::deque<Outgoing> outbox_;
    std::map<std::uint64_t, std::string> received_;  // worker: units by rank 0's id
};

}  // namespace droptort
