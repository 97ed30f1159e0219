// Messages between the ranks of a sweep run under mpirun. The sweep's
// coordinator and workers speak through this interface only; the one
// implementation that includes mpi.h is mpi/mpi_channel.cpp, linked into the
// screwdem command (without MPI, mpi/no_mpi_channel.cpp says how to get it).
#pragma once

#include <memory>
#include <optional>
#include <string>

namespace screwdem {

/// One short message: what it is, a task index, and text (a status, a hash).
struct RankMessage {
  int from = -1;  ///< sending rank (filled in on receipt)
  std::string kind;
  int task = -1;
  std::string text;
};

class RankChannel {
 public:
  virtual ~RankChannel() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  /// Ranks on this node (to share its cores), 1 when unknown.
  virtual int local_size() const = 0;
  virtual void send(int to, const RankMessage& message) = 0;
  /// A message from any rank if one has arrived; never blocks.
  virtual std::optional<RankMessage> poll() = 0;
  /// End every rank now (an error that leaves the others waiting).
  [[noreturn]] virtual void abort(int code) = 0;
};

/// Whether this process was started by mpirun/srun (MPI's environment).
bool launched_by_mpi();

/// Join the ranks (MPI_Init; MPI_Finalize when the channel is destroyed).
/// Without MPI built in: throws Error saying how to get it.
std::unique_ptr<RankChannel> open_mpi_channel();

/// Encoding of a message as one line of text, for the channel's wire.
std::string encode_message(const RankMessage& message);
RankMessage decode_message(const std::string& wire, int from);

}  // namespace screwdem
