#include "experiments/mpi/work_farm.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "experiments/mpi/mpi_session.hpp"

#if DROPTORT_MPI
#include "experiments/mpi/mpi_wait.hpp"
#endif

namespace droptort {

namespace {

enum Tag : int { kTask = 1, kResult = 2, kError = 3, kProgress = 4, kStop = 5 };

std::string with_id(std::uint64_t id, const std::string& bytes) {
    std::string m(sizeof id + bytes.size(), '\0');
    std::memcpy(m.data(), &id, sizeof id);
    std::memcpy(m.data() + sizeof id, bytes.data(), bytes.size());
    return m;
}

std::uint64_t id_of(const std::string& m) {
    std::uint64_t id = 0;
    if (m.size() < sizeof id) throw std::runtime_error("MPI: a farm message without its unit id");
    std::memcpy(&id, m.data(), sizeof id);
    return id;
}

}  // namespace

struct WorkFarm::Batch {
    const Done* done = nullptr;
    std::size_t remaining = 0;  // units not finished nor dropped
    std::string error;
    bool stopped = false;
    std::mutex done_mu;  // done() one at a time
};

#if DROPTORT_MPI

namespace {

MPI_Comm& comm_of(void* c) {
    return *static_cast<MPI_Comm*>(c);
}

// A message waiting on 'comm', received whole; false if none.
bool receive(MPI_Comm comm, std::string& bytes, int& source, int& tag) {
    int flag = 0;
    MPI_Status st;
    MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, comm, &flag, &st);
    if (!flag) return false;
    int n = 0;
    MPI_Get_count(&st, MPI_BYTE, &n);
    bytes.assign(static_cast<std::size_t>(n), '\0');
    MPI_Recv(bytes.data(), n, MPI_BYTE, st.MPI_SOURCE, st.MPI_TAG, comm, MPI_STATUS_IGNORE);
    source = st.MPI_SOURCE;
    tag = st.MPI_TAG;
    return true;
}

// A blocking MPI_Send spins in OpenMPI's progress loop until the message is out, which can
// wait for the receiver's next poll (up to 1 ms): measured, 0.56 ms of CPU per result a
// sweep's rank sent, 7% of a core. An MPI_Isend waited on with short sleeps costs none of it.
void send(MPI_Comm comm, int dest, int tag, const std::string& bytes) {
    MPI_Request r;
    MPI_Isend(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, dest, tag, comm, &r);
    mpi_wait_quietly(r);
}

}  // namespace

WorkFarm::WorkFarm(Task task, const std::atomic<long>* progress, int slots, int queued)
    : task_(std::move(task)),
      progress_(progress),
      rank_(mpi_rank()),
      size_(mpi_size()),
      slots_(slots > 0 ? slots : local_slots()) {
    auto* comm = new MPI_Comm;
    comm_ = comm;
    MPI_Request r;
    MPI_Comm_idup(MPI_COMM_WORLD, comm, &r);  // the farm's messages never meet another's
    mpi_wait_quietly(r);
    // Rank 0 learns how many units each rank runs at once, and keeps 'queued' more per slot
    // waiting on the other ranks: a slot that frees takes a queued unit at once instead of
    // idling while its result travels to rank 0 and a new unit back (each side's polling
    // adds up to a millisecond; a sweep's unit of 8 droplets takes about ten).
    free_slots_.assign(static_cast<std::size_t>(size_), 0);
    MPI_Igather(&slots_, 1, MPI_INT, free_slots_.data(), 1, MPI_INT, 0, *comm, &r);
    mpi_wait_quietly(r);
    total_slots_ = 0;
    for (int n : free_slots_) total_slots_ += n;
    for (int rank = 1; rank < size_; ++rank) free_slots_[static_cast<std::size_t>(rank)] *= 1 + std::max(0, queued);
    rank_progress_.assign(static_cast<std::size_t>(size_), 0);
    compute_ = std::thread([this] { compute_loop(); });
    if (rank_ == 0) dispatcher_ = std::thread([this] { dispatch_loop(); });
}

WorkFarm::~WorkFarm() {
    {
        std::lock_guard<std::mutex> lk(mu_);
        closing_ = true;
    }
    cv_.notify_all();
    if (dispatcher_.joinable()) dispatcher_.join();  // sends STOP once nothing is in flight
    if (compute_.joinable()) compute_.join();
    MPI_Comm_free(&comm_of(comm_));
    delete static_cast<MPI_Comm*>(comm_);
}

void WorkFarm::dispatch_loop() {
    MPI_Comm comm = comm_of(comm_);
    std::string bytes;
    IdleBackoff backoff;
    for (;;) {
        bool busy = false;
        for (;;) {  // hand pending units to ranks with a free slot (the freest first)
            Job job{};
            int dest = 0;
            std::uint64_t id = 0;
            {
                std::lock_guard<std::mutex> lk(mu_);
                if (pending_.empty()) break;
                for (int r = 1; r < size_; ++r)
                    if (free_slots_[static_cast<std::size_t>(r)] >
                        (dest ? free_slots_[static_cast<std::size_t>(dest)] : 0))
                        dest = r;
                if (!dest) break;
                job = pending_.front();
                pending_.pop_front();
                --free_slots_[static_cast<std::size_t>(dest)];
                id = next_id_++;
                remote_[id] = job;
                ++traffic_.messages;
                traffic_.bytes += static_cast<long long>(sizeof id + job.unit->size());
            }
            send(comm, dest, kTask, with_id(id, *job.unit));
            busy = true;
        }
        int source = 0, tag = 0;
        while (receive(comm, bytes, source, tag)) {
            busy = true;
            Job job{};
            {
                std::lock_guard<std::mutex> lk(mu_);
                ++traffic_.messages;
                traffic_.bytes += static_cast<long long>(bytes.size());
                if (tag == kProgress) {
                    long v = 0;
                    std::memcpy(&v, bytes.data(), std::min(bytes.size(), sizeof v));
                    long& p = rank_progress_[static_cast<std::size_t>(source)];
                    remote_progress_ += v - p;
                    p = v;
                    continue;
                }
                const auto it = remote_.find(id_of(bytes));
                if (it == remote_.end())
                    throw std::logic_error("MPI: a result for a unit never sent");
                job = it->second;
                remote_.erase(it);
                ++free_slots_[static_cast<std::size_t>(source)];
                ++traffic_.remote_tasks;
            }
            std::string payload = bytes.substr(sizeof(std::uint64_t));
            if (tag == kResult)
                finish(*job.batch, job.index, std::move(payload), "");
            else
                finish(*job.batch, job.index, "",
                       "rank " + std::to_string(source) + ": " + payload);
        }
        {
            std::lock_guard<std::mutex> lk(mu_);
            if (closing_ && remote_.empty()) break;
        }
        busy ? backoff.busy() : backoff.idle();
    }
    for (int r = 1; r < size_; ++r) send(comm, r, kStop, "");
}

void WorkFarm::serve() {
    MPI_Comm comm = comm_of(comm_);
    std::string bytes;
    long running = 0, reported = progress_ ? progress_->load() : 0;
    IdleBackoff backoff;
    auto last_report = std::chrono::steady_clock::now();
    for (bool stop = false; !stop;) {
        bool busy = false;
        // Progress before results: rank 0 receives a rank's messages in order, so it has
        // every report before it stops listening.
        const auto now = std::chrono::steady_clock::now();
        if (progress_ && running > 0 && now - last_report > std::chrono::milliseconds(500) &&
            progress_->load() != reported) {
            reported = progress_->load();
            last_report = now;
            std::string m(sizeof reported, '\0');
            std::memcpy(m.data(), &reported, sizeof reported);
            send(comm, 0, kProgress, m);
        }
        std::deque<Outgoing> out;
        {
            std::lock_guard<std::mutex> lk(mu_);
            out.swap(outbox_);
        }
        for (const Outgoing& o : out) {
            if (progress_ && progress_->load() != reported) {
                reported = progress_->load();
                std::string m(sizeof reported, '\0');
                std::memcpy(m.data(), &reported, sizeof reported);
                send(comm, 0, kProgress, m);
            }
            send(comm, 0, o.error ? kError : kResult, with_id(o.id, o.bytes));
            --running;
            busy = true;
        }
        int source = 0, tag = 0;
        while (receive(comm, bytes, source, tag)) {
            busy = true;
            if (tag == kStop) {
                stop = true;
                break;
            }
            const std::uint64_t id = id_of(bytes);
            {
                std::lock_guard<std::mutex> lk(mu_);
                std::string& unit = received_[id];
                unit = bytes.substr(sizeof id);
                pending_.push_back(Job{nullptr, static_cast<std::size_t>(id), &unit});
            }
            ++running;
            cv_.notify_all();
        }
        busy ? backoff.busy() : backoff.idle();
    }
    {
        std::lock_guard<std::mutex> lk(mu_);
        closing_ = true;
    }
    cv_.notify_all();
    compute_.join();
}

#else  // built without MPI: mpi_size() is 1 and no command builds a farm

WorkFarm::WorkFarm(Task task, const std::atomic<long>* progress, int, int)
    : task_(std::move(task)), progress_(progress) {
    throw std::logic_error("droptort was built without MPI");
}
WorkFarm::~WorkFarm() = default;
void WorkFarm::dispatch_loop() {}
void WorkFarm::serve() {}

#endif

bool WorkFarm::next_local(Job& job) {
    std::unique_lock<std::mutex> lk(mu_);
    cv_.wait(lk, [&] { return closing_ || !pending_.empty(); });
    if (pending_.empty()) return false;
    job = pending_.front();
    pending_.pop_front();
    if (job.batch) ++traffic_.tasks;
    return true;
}

void WorkFarm::compute_loop() {
    // One loop per slot, each taking units as it frees up; a unit runs isolated, so a slot
    // waiting inside the unit's own parallel loops never picks up another slot's work.
    tbb::parallel_for(
        tbb::blocked_range<int>(0, slots_, 1),
        [&](const tbb::blocked_range<int>&) {
            for (Job job{}; next_local(job);) {
                std::string out, error;
                try {
                    tbb::this_task_arena::isolate([&] { out = task_(*job.unit); });
                } catch (const std::exception& e) {
                    error = *e.what() ? e.what() : "unknown error";
                } catch (...) {
                    error = "unknown error";
                }
                if (job.batch) {
                    finish(*job.batch, job.index, std::move(out),
                           error.empty() ? "" : "rank 0: " + error);
                } else {
                    std::lock_guard<std::mutex> lk(mu_);
                    outbox_.push_back(
                        {job.index, !error.empty(), error.empty() ? std::move(out) : error});
                    received_.erase(job.index);
                }
            }
        },
        tbb::simple_partitioner());
}

void WorkFarm::drop_pending(Batch& b) {
    for (auto it = pending_.begin(); it != pending_.end();)
        if (it->batch == &b) {
            it = pending_.erase(it);
            --b.remaining;
        } else {
            ++it;
        }
}

void WorkFarm::finish(Batch& b, std::size_t index, std::string result, std::string error) {
    if (error.empty()) {
        std::lock_guard<std::mutex> g(b.done_mu);
        try {
            (*b.done)(index, std::move(result));
        } catch (const std::exception& e) {
            error = std::string("rank 0: ") + e.what();
        }
    }
    {
        std::lock_guard<std::mutex> lk(mu_);
        if (!error.empty() && b.error.empty()) {
            b.error = error;
            drop_pending(b);
        }
        --b.remaining;
    }
    cv_.notify_all();
}

void WorkFarm::run(const std::vector<std::string>& units, const Done& done,
                   const std::function<bool()>& stop) {
    Batch b;
    b.done = &done;
    b.remaining = units.size();
    {
        std::lock_guard<std::mutex> lk(mu_);
        for (std::size_t i = 0; i < units.size(); ++i) pending_.push_back(Job{&b, i, &units[i]});
    }
    cv_.notify_all();
    std::unique_lock<std::mutex> lk(mu_);
    while (b.remaining > 0) {
        cv_.wait_for(lk, std::chrono::milliseconds(100));
        if (stop && !b.stopped && stop()) {
            b.stopped = true;
            drop_pending(b);
        }
    }
    if (!b.error.empty()) throw std::runtime_error(b.error);
}

void report_traffic(const FarmTraffic& t, bool quiet, const char* command) {
    if (quiet) return;
    std::fprintf(
        stderr, "%s: MPI: %ld units over %d ranks (%ld on other ranks), %ld messages, %lld bytes\n",
        command, t.tasks, mpi_size(), t.remote_tasks, t.messages, t.bytes);
}

FarmTraffic WorkFarm::traffic() const {
    std::lock_guard<std::mutex> lk(mu_);
    FarmTraffic t = traffic_;
    t.tasks += t.remote_tasks;  // counted so far: those rank 0 ran itself
    return t;
}

}  // namespace droptort
