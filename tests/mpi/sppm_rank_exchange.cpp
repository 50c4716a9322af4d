// photon::mpi::sppm_rank_exchange (photon/mpi/sppm_exchange.hpp), the exchange a program of one's
// own shares SPPM iterations through (photon-render-mpi goes through its cluster instead, so this
// is the header's only test). Under `mpirun -n R` every rank renders cornell-glass 64 x 48 by
// iterate_sharded and gather_state over `make_sppm_exchange(group)`, then compares, bit for bit,
// its image, radii and counts with the ones it renders alone by iterate(): the one-process state.
// Each rank computes that reference itself, so no byte of it travels. What the comparison catches
// (tests/render/sppm_shard_test.cpp shows that parts merged out of rank order give other bits): a
// share that is not {rank, ranks}, a gather that does not return the parts in rank order, and a
// part cut or mixed up on the way. Also checked: the exchange's share, and that a rank that finds
// a difference fails every rank (process_group::fail), so mpirun exits non-zero. On one machine
// the ranks build each iteration's grid together (group.team(), photon/mpi/shared_team.hpp).
//   sppm_rank_exchange [THREADS]      (a rank's threads; default 1)
//   sppm_rank_exchange draw BAD OUT   (rank_fails.cmake's form: rank BAD throws at its 2nd batch
//                                      ticket, in iteration 0 or 1, while the others go on
//                                      drawing; every rank must then stop with its message, exit
//                                      non-zero, and never hang; OUT is never written)
//   sppm_rank_exchange camera BAD OUT (the same, but the rounds are MPI messages, with no team,
//                                      and rank BAD finds the last rank's camera part of iteration
//                                      1 cut short, and throws decoding it, while the others go on
//                                      into the photons and their round: they must meet its
//                                      failure there)
//   sppm_rank_exchange team BAD OUT   (the same with the team: rank BAD throws at its first sync of
//                                      the team (its visible points written, before the grid)
//                                      while the others wait in that sync: they must meet its
//                                      failure there)
#include <photon/mpi/process_group.hpp>
#include <photon/mpi/sppm_exchange.hpp>
#include <photon/render/sppm.hpp>
#include <photon/render/sppm_shard.hpp>
#include <photon/scene/build.hpp>
#include <photon/scene/parser.hpp>
#include <photon/scene/plane.hpp>
#include <photon/scene/scene.hpp>
#include <photon/scene/sphere.hpp>

#include <algorithm>
#include <cstddef>
#include <cstdio>
#include <exception>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace {

using scene_t = photon::scene<photon::sphere, photon::plane>;

photon::sppm_options options() {
    photon::sppm_options o;
    o.photons_per_iteration = 10'000;
    o.initial_radius = 0.3;
    o.batch_size = 1000; // 10 batches: 3 ranks take 3, 3, 4
    return o;
}

photon::render_options shared(unsigned threads) {
    photon::render_options s;
    s.width = 64;
    s.height = 48;
    s.seed = 33;
    s.threads = threads;
    return s;
}

/// A rank's team, which throws at its `at`-th sync instead of syncing (`at` 0: never).
class failing_team final : public photon::grid_team {
public:
    failing_team(photon::grid_team& team, int at) : team_(&team), at_(at) {}
    [[nodiscard]] unsigned rank() const noexcept override { return team_->rank(); }
    [[nodiscard]] unsigned ranks() const noexcept override { return team_->ranks(); }
    [[nodiscard]] std::byte* region(std::size_t k, std::size_t bytes) override { return team_->region(k, bytes); }
    void sync(std::string_view failure) override {
        if (++syncs_ == at_) throw std::runtime_error("injected failure before the team's sync");
        team_->sync(failure);
    }

private:
    photon::grid_team* team_;
    int at_, syncs_ = 0;
};

/// The ranks' exchange, but on rank `bad` (past the ranks: nobody), by `how`: "draw" throws at its
/// 2nd ticket (every rank draws at least one, its closing ticket, an iteration, so that is reached
/// in iteration 0 or 1); "camera" cuts the last part of its 3rd round (iteration 1's camera round)
/// to 10 bytes, so that its take_camera throws.
struct failing_exchange : photon::mpi::sppm_rank_exchange {
    failing_exchange(photon::mpi::sppm_rank_exchange e, bool fails, std::string how)
        : photon::mpi::sppm_rank_exchange(std::move(e)), fails_(fails), how_(std::move(how)) {}
    [[nodiscard]] std::size_t claim_batch(std::size_t batches) {
        if (fails_ && how_ == "draw" && ++draws_ == 2) throw std::runtime_error("injected failure while drawing batches");
        return photon::mpi::sppm_rank_exchange::claim_batch(batches);
    }
    [[nodiscard]] photon::sppm_parts all_gather(std::span<const std::byte> mine) {
        const photon::sppm_parts parts = photon::mpi::sppm_rank_exchange::all_gather(mine);
        if (!fails_ || how_ != "camera" || ++rounds_ != 3) return parts;
        cut_.assign(parts.begin(), parts.end());
        cut_.back() = cut_.back().first(std::min<std::size_t>(10, cut_.back().size()));
        return cut_;
    }

private:
    bool fails_;
    std::string how_;
    int draws_ = 0, rounds_ = 0;
    std::vector<std::span<const std::byte>> cut_;
};

} // namespace

int main(int argc, char** argv) {
    const photon::mpi::environment mpi(argc, argv);
    const bool by_messages = argc > 1 && std::string(argv[1]) == "camera"; // so that there is a camera part to cut
    photon::mpi::process_group group(mpi, by_messages ? photon::mpi::round_transport::messages : photon::mpi::round_transport::automatic);
    const std::string me = "sppm_rank_exchange: rank " + std::to_string(group.rank()) + " of " + std::to_string(group.ranks());
    try {
        const std::string how = argc > 1 ? argv[1] : "";
        const bool draw = how == "draw" || how == "camera" || how == "team";
        if (draw && argc != 4) throw std::runtime_error("usage: sppm_rank_exchange draw|camera|team BAD OUT");
        if (how == "team" && group.team() == nullptr) throw std::runtime_error("team: the ranks share no memory here");
        const unsigned threads = argc > 1 && !draw ? unsigned(std::stoul(argv[1])) : 1u;
        const unsigned bad = draw ? unsigned(std::stoul(argv[2])) : group.ranks();
        const auto scene = photon::make_scene<scene_t>(photon::read_scene_file(PHOTON_SCENES_DIR "/cornell-glass.txt"));
        constexpr int iterations = 3;

        photon::sppm_renderer<scene_t> alone(scene, *scene.view(), options(), shared(1));
        for (int i = 0; i < iterations; ++i) alone.iterate();
        if (!(alone.image().mean().x > 0.0)) throw std::runtime_error("the one-process image is black: nothing to compare");

        photon::sppm_renderer<scene_t> sharded(scene, *scene.view(), options(), shared(threads));
        failing_exchange exchange(photon::mpi::make_sppm_exchange(group), group.rank() == bad, how);
        const photon::sppm_share s = exchange.share();
        if (s.rank != group.rank() || s.ranks != group.ranks())
            throw std::runtime_error("the exchange's share is {" + std::to_string(s.rank) + ", " + std::to_string(s.ranks) + "}");
        std::size_t photon_bytes = 0;
        std::unique_ptr<failing_team> team;
        if (group.team()) team = std::make_unique<failing_team>(*group.team(), how == "team" && group.rank() == bad ? 1 : 0);
        for (int i = 0; i < iterations; ++i) photon_bytes += photon::iterate_sharded(sharded, exchange, team.get()).photons;
        (void)photon::gather_state(sharded, exchange);

        if (sharded.iterations_done() != iterations) throw std::runtime_error("iterations done: " + std::to_string(sharded.iterations_done()));
        if (!(sharded.image() == alone.image())) throw std::runtime_error("the image differs from one process's");
        if (sharded.radii() != alone.radii()) throw std::runtime_error("the radii differ from one process's");
        if (sharded.counts() != alone.counts()) throw std::runtime_error("the counts differ from one process's");
        group.check(); // every rank agrees before any says so
        std::printf("%s: image, radii and counts equal one process's (%zu photon bytes sent in %d iterations)\n",
                    me.c_str(), photon_bytes, iterations);
        return 0;
    } catch (const photon::sharing_failure& e) {
        std::fprintf(stderr, "%s stops: %s\n", me.c_str(), e.what());
        return 1;
    } catch (const std::exception& e) {
        try {
            group.fail(1, e.what());
        } catch (const std::exception& f) {
            std::fprintf(stderr, "%s stops: %s\n", me.c_str(), f.what());
        }
        return 1;
    }
}
