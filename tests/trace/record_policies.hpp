#pragma once
// Event policies shared by the keyed-emission tests (emission_test.cpp, sharing_test.cpp): paths
// that leave several records, rare records, or none.
#include <photon/core/photon.hpp>
#include <photon/trace/event_policy.hpp>

namespace photon::test {

/// A multi-record policy: the roulette rule, but a copy of the photon (stuck at the hit, power on
/// arrival) is recorded at every event before the rule decides: 1 to max_bounce + 2 records a path.
template <class Rule>
struct record_every_hit {
    Rule rule;

    template <class Hit, class Rng, class Sink>
    event_step at_event(const path_event<Hit>& e, Rng& rng, Sink& out) const {
        photon_t copy = e.photon;
        copy.stick(dvec3(e.hit.point), e.hit.surface);
        out.push_back(copy);
        return rule.at_event(e, rng, out);
    }
};

/// A policy that records rarely: at the first event, only a photon emitted steeply toward +x
/// (the spec's emission directions put well under a third of the photons there), then the
/// roulette rule `Rule` goes on. A target of N records then meets the cap of
/// max_emitted_per_photon * N = 3N emitted photons first.
template <class Rule>
struct rare_records {
    Rule rule;
    template <class Hit, class Rng, class Sink>
    event_step at_event(const path_event<Hit>& e, Rng& rng, Sink& out) const {
        if (e.path.bounce == 0 && e.photon.direction().x > 0.8) out.push_back(e.photon);
        no_records none;
        return rule.at_event(e, rng, none);
    }
};

/// Stops every path at its first hit, recording nothing.
struct never_records {
    template <class Hit, class Rng, class Sink>
    event_step at_event(const path_event<Hit>&, Rng&, Sink&) const {
        return event_step::stop(path_end::absorbed);
    }
};

} // namespace photon::test
