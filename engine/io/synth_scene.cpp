#include "io/synth_scene.hpp"

#include "io/synth_room.hpp"

namespace semap::io::synth {

Room generate_room(std::uint64_t seed, const RoomOptions& options) {
  // A crowded draw may leave no space for some class: draw again from a derived seed, so every
  // room has all 13 classes. The last draw is kept whatever it holds.
  for (std::uint64_t attempt = 0;; ++attempt) {
    Room room;
    room.seed = seed;
    const bool complete = RoomGenerator(room, attempt == 0 ? seed : hash(seed, 0xa77e, attempt), options).run();
    if (complete || attempt == 50) return room;
  }
}

}  // namespace semap::io::synth
