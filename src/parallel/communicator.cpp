#include "ehm/parallel/communicator.hpp"

#include <cstdlib>
#include <fmt/format.h>
#include <stdexcept>

#ifdef EHM_HAVE_MPI
#include <mpi.h>
#endif

namespace ehm {

#ifdef EHM_HAVE_MPI

bool built_with_mpi() {
    return true;
}

Communicator Communicator::world() {
    Communicator c;
    int started = 0, ended = 0;
    MPI_Initialized(&started);
    MPI_Finalized(&ended);
    if (started && !ended) {
        MPI_Comm_rank(MPI_COMM_WORLD, &c.rank_);
        MPI_Comm_size(MPI_COMM_WORLD, &c.size_);
    }
    return c;
}

double Communicator::max(double value) const {
    if (size_ > 1)
        MPI_Allreduce(MPI_IN_PLACE, &value, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
    return value;
}

long Communicator::max(long value) const {
    if (size_ > 1)
        MPI_Allreduce(MPI_IN_PLACE, &value, 1, MPI_LONG, MPI_MAX, MPI_COMM_WORLD);
    return value;
}

void Communicator::barrier() const {
    if (size_ > 1)
        MPI_Barrier(MPI_COMM_WORLD);
}

void Communicator::allgatherv(std::span<const double> mine, std::span<double> all,
                              std::span<const int> counts) const {
    if (static_cast<int>(counts.size()) != size_)
        throw std::logic_error("allgatherv: one count per rank");
    if (size_ == 1) {
        std::copy(mine.begin(), mine.end(), all.begin());
        return;
    }
    std::vector<int> displacement(counts.size(), 0);
    for (std::size_t r = 1; r < counts.size(); ++r)
        displacement[r] = displacement[r - 1] + counts[r - 1];
    MPI_Allgatherv(mine.data(), static_cast<int>(mine.size()), MPI_DOUBLE, all.data(),
                   counts.data(), displacement.data(), MPI_DOUBLE, MPI_COMM_WORLD);
}

std::vector<double> Communicator::allgatherv(std::span<const double> mine) const {
    if (size_ == 1)
        return {mine.begin(), mine.end()};
    std::vector<int> counts(size_);
    int count = static_cast<int>(mine.size());
    MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD);
    long total = 0;
    for (const int c : counts)
        total += c;
    std::vector<double> all(static_cast<std::size_t>(total));
    allgatherv(mine, all, counts);
    return all;
}

struct Communicator::Exchange::Requests {
    std::vector<MPI_Request> list;
    ~Requests() {
        for (auto &r : list)
            if (r != MPI_REQUEST_NULL)
                MPI_Request_free(&r);
    }
};

void Communicator::Exchange::receive(int from, std::span<double> into, int tag) {
    MPI_Request r = MPI_REQUEST_NULL;
    MPI_Recv_init(into.data(), static_cast<int>(into.size()), MPI_DOUBLE, from, tag, MPI_COMM_WORLD,
                  &r);
    requests_->list.push_back(r);
}

void Communicator::Exchange::send(int to, std::span<const double> what, int tag) {
    MPI_Request r = MPI_REQUEST_NULL;
    MPI_Send_init(what.data(), static_cast<int>(what.size()), MPI_DOUBLE, to, tag, MPI_COMM_WORLD,
                  &r);
    requests_->list.push_back(r);
}

void Communicator::Exchange::start() {
    if (!requests_->list.empty())
        MPI_Startall(static_cast<int>(requests_->list.size()), requests_->list.data());
}

void Communicator::Exchange::wait() {
    if (!requests_->list.empty())
        MPI_Waitall(static_cast<int>(requests_->list.size()), requests_->list.data(),
                    MPI_STATUSES_IGNORE);
}

namespace {

// Whether a launcher (mpirun, mpiexec, srun) started this process: Open MPI, MPICH / Slurm
// (PMI) and PMIx set these. Without one the process is one rank and MPI is not started at
// all, so a plain run neither pays for MPI_Init nor carries its allocations (which the leak
// checker reports: they outlive MPI_Finalize).
bool launched_by_mpi() {
    for (const char *name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"})
        if (std::getenv(name) != nullptr)
            return true;
    return false;
}

} // namespace

MpiSession::MpiSession(int &argc, char **&argv) {
    if (!launched_by_mpi())
        return;
    int provided = 0;
    // Funneled: only the main thread calls MPI; OpenMP threads compute between the calls.
    MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
    started_ = true;
}

MpiSession::~MpiSession() {
    if (started_)
        MPI_Finalize();
}

void MpiSession::abort(int code) {
    MPI_Abort(MPI_COMM_WORLD, code);
    std::exit(code); // not reached
}

#else

bool built_with_mpi() {
    return false;
}

Communicator Communicator::world() {
    return {};
}
double Communicator::max(double value) const {
    return value;
}
long Communicator::max(long value) const {
    return value;
}
void Communicator::barrier() const {}

void Communicator::allgatherv(std::span<const double> mine, std::span<double> all,
                              std::span<const int> /*counts*/) const {
    std::copy(mine.begin(), mine.end(), all.begin());
}

std::vector<double> Communicator::allgatherv(std::span<const double> mine) const {
    return {mine.begin(), mine.end()};
}

struct Communicator::Exchange::Requests {};
void Communicator::Exchange::receive(int, std::span<double>, int) {
    throw std::logic_error("halo exchange without MPI");
}
void Communicator::Exchange::send(int, std::span<const double>, int) {
    throw std::logic_error("halo exchange without MPI");
}
void Communicator::Exchange::start() {}
void Communicator::Exchange::wait() {}

MpiSession::MpiSession(int &, char **&) {}
MpiSession::~MpiSession() = default;
void MpiSession::abort(int code) {
    std::exit(code);
}

#endif

Communicator::Exchange::Exchange() : requests_(std::make_unique<Requests>()) {}
Communicator::Exchange::~Exchange() = default;
Communicator::Exchange::Exchange(Exchange &&) noexcept = default;
Communicator::Exchange &Communicator::Exchange::operator=(Exchange &&) noexcept = default;

} // namespace ehm
