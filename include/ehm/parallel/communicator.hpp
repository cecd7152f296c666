#pragma once
// The ranks of a distributed run (MPI_COMM_WORLD under mpirun) or the one rank of a plain
// process. Everything a distributed run needs from MPI passes through here, so the rest of the
// code neither includes mpi.h nor changes when the library is built without MPI: then every
// communicator is the one-rank communicator, whose collectives return their input.
//
// Every collective that can reach an output is exact (min, max, or values moved whole), so a
// run's results do not depend on the rank count (docs/developer.md, "Distributed runs").
#include <memory>
#include <span>
#include <vector>

namespace ehm {

class Communicator {
public:
    // One rank, no MPI.
    Communicator() = default;
    // MPI_COMM_WORLD when MPI is initialised (MpiSession), else one rank.
    static Communicator world();

    [[nodiscard]] int rank() const { return rank_; }
    [[nodiscard]] int size() const { return size_; }
    [[nodiscard]] bool root() const { return rank_ == 0; }
    [[nodiscard]] bool distributed() const { return size_ > 1; }

    [[nodiscard]] double max(double value) const;
    [[nodiscard]] long max(long value) const;
    void barrier() const;
    // Every rank's `mine` concatenated in rank order into `all` (sized the sum of `counts`;
    // counts[r] is rank r's number of values).
    void allgatherv(std::span<const double> mine, std::span<double> all,
                    std::span<const int> counts) const;
    // Every rank's `mine`, of any length, concatenated in rank order (the counts are
    // exchanged first).
    [[nodiscard]] std::vector<double> allgatherv(std::span<const double> mine) const;

    // Point-to-point messages of fixed buffers, started and completed together: the halo
    // exchange's persistent requests (MPI_Send_init / MPI_Recv_init).
    class Exchange {
    public:
        Exchange();
        ~Exchange();
        Exchange(Exchange &&) noexcept;
        Exchange &operator=(Exchange &&) noexcept;
        // Before start(): one receive into `into` from rank `from`, one send of `what` to `to`.
        void receive(int from, std::span<double> into, int tag);
        void send(int to, std::span<const double> what, int tag);
        void start();
        void wait();

    private:
        struct Requests;
        std::unique_ptr<Requests> requests_;
    };

private:
    int rank_ = 0, size_ = 1; // of MPI_COMM_WORLD when size_ > 1
};

// MPI_Init_thread / MPI_Finalize around main, when the library has MPI and a launcher
// (mpirun, mpiexec, srun) started the process; otherwise nothing (one rank).
class MpiSession {
public:
    MpiSession(int &argc, char **&argv);
    ~MpiSession();
    MpiSession(const MpiSession &) = delete;
    MpiSession &operator=(const MpiSession &) = delete;
    // Ends every rank at once (MPI_Abort) with this exit code: for an error only some ranks
    // saw, which would leave the others waiting in a collective.
    [[noreturn]] static void abort(int code);

private:
    bool started_ = false;
};

// Whether this library was built with MPI (ehmsph --version says it).
bool built_with_mpi();

} // namespace ehm
