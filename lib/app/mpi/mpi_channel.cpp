// The sweep's rank channel over MPI: the only file that includes mpi.h.
// Messages are short strings on one tag; poll() probes without blocking so
// that an idle coordinator sleeps instead of spinning a core in MPI_Recv.
// the C API only: no MPI C++ bindings
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>

#include <cstdlib>
#include <string>

#include "core/error.h"
#include "app/rank_channel.h"

namespace screwdem {
namespace {

constexpr int kTag = 17;

class MpiChannel final : public RankChannel {
 public:
  MpiChannel() {
    // the ranks start `screwdem run` children (fork + exec, no MPI in them)
    setenv("OMPI_MCA_mpi_warn_on_fork", "0", 0);
    int initialised = 0;
    MPI_Initialized(&initialised);
    if (!initialised && MPI_Init(nullptr, nullptr) != MPI_SUCCESS) throw Error("MPI_Init failed");
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
    MPI_Comm node;
    MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, rank_, MPI_INFO_NULL, &node);
    MPI_Comm_size(node, &local_size_);
    MPI_Comm_free(&node);
  }
  ~MpiChannel() override { MPI_Finalize(); }

  int rank() const override { return rank_; }
  int size() const override { return size_; }
  int local_size() const override { return local_size_; }

  void send(int to, const RankMessage& message) override {
    const std::string wire = encode_message(message);
    if (MPI_Send(wire.data(), static_cast<int>(wire.size()), MPI_CHAR, to, kTag, MPI_COMM_WORLD) !=
        MPI_SUCCESS)
      throw Error("MPI_Send to rank " + std::to_string(to) + " failed");
  }

  [[noreturn]] void abort(int code) override {
    MPI_Abort(MPI_COMM_WORLD, code);
    std::_Exit(code);
  }

  std::optional<RankMessage> poll() override {
    int waiting = 0;
    MPI_Status status;
    MPI_Iprobe(MPI_ANY_SOURCE, kTag, MPI_COMM_WORLD, &waiting, &status);
    if (!waiting) return std::nullopt;
    int count = 0;
    MPI_Get_count(&status, MPI_CHAR, &count);
    std::string wire(static_cast<std::size_t>(count), '\0');
    MPI_Recv(wire.data(), count, MPI_CHAR, status.MPI_SOURCE, kTag, MPI_COMM_WORLD,
             MPI_STATUS_IGNORE);
    return decode_message(wire, status.MPI_SOURCE);
  }

 private:
  int rank_ = 0, size_ = 1, local_size_ = 1;
};

}  // namespace

std::unique_ptr<RankChannel> open_mpi_channel() { return std::make_unique<MpiChannel>(); }

}  // namespace screwdem
