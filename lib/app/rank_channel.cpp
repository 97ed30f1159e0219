#include "app/rank_channel.h"

#include <cstdlib>

#include "core/error.h"

namespace screwdem {

bool launched_by_mpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "MPI_LOCALNRANKS"})
    if (const char* s = std::getenv(v); s && *s) return true;
  return false;
}

// "kind task text": the kind has no spaces, the text may
std::string encode_message(const RankMessage& m) {
  return m.kind + " " + std::to_string(m.task) + " " + m.text;
}

RankMessage decode_message(const std::string& wire, int from) {
  RankMessage m;
  m.from = from;
  const std::size_t a = wire.find(' ');
  const std::size_t b = a == std::string::npos ? a : wire.find(' ', a + 1);
  if (b == std::string::npos)
    throw Error("sweep: a malformed message from rank " + std::to_string(from));
  m.kind = wire.substr(0, a);
  m.task = std::stoi(wire.substr(a + 1, b - a - 1));
  m.text = wire.substr(b + 1);
  return m;
}

}  // namespace screwdem
