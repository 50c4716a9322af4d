#pragma once
/// \file
/// Tracer options for tests, set field by field (designated initialisers would trip
/// -Wmissing-field-initializers whenever tracer_options gains a member).
#include <photon/trace/tracer.hpp>

#include <cstdint>

namespace photon::test {

/// Default options with the given seed and, when non-zero, give_up_after.
[[nodiscard]] inline tracer_options options_with(std::uint64_t seed, std::uint64_t give_up_after = 0) {
    tracer_options o;
    o.seed = seed;
    if (give_up_after != 0) o.give_up_after = give_up_after;
    return o;
}

} // namespace photon::test
