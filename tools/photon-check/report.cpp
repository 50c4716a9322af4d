// photon-check's text and JSON reports. See report.hpp.
#include "report.hpp"

#include <cmath>
#include <cstdio>
#include <string>

namespace photon::check {

namespace {

std::string format(const char* pattern, auto... values) {
    char buffer[512];
    std::snprintf(buffer, sizeof buffer, pattern, values...);
    return buffer;
}

double percent(std::size_t x, std::size_t n) { return n ? 100.0 * double(x) / double(n) : 0.0; }

std::string verdict(const check_result& r) {
    if (r.pass) return "PASS\n";
    std::string out = "FAIL\n";
    for (const auto& reason : r.reasons) out += "  - " + reason + "\n";
    if (!r.causes.empty()) {
        out += "likely cause:\n";
        for (const auto& c : r.causes) out += std::string("  - ") + describe(c.what) + ": " + c.evidence + "\n";
    }
    return out;
}

} // namespace

std::string text_report(const check_result& r, bool quiet) {
    if (quiet) return verdict(r);
    const auto& o = r.options;
    std::string out;
    out += format("photon-check: scene %s, %zu surfaces, %zu light(s)\n", r.scene_file.c_str(), r.surfaces.size(), r.lights);
    out += format("reference: the library's spec run, seed %llu: %zu caustic, %zu global photons\n",
                  static_cast<unsigned long long>(o.seed), r.caustic.reference_photons, r.global.reference_photons);
    out += "tolerance: a photon x is on a surface when its distance to it is at most "
           "1e-5 * max(1, |x|_inf), decided exactly (CGAL Epeck)\n\n";

    out += format("%-14s %-7s %21s %21s\n", "surface", "kind", o.caustic_label.c_str(), o.global_label.c_str());
    out += format("%-14s %-7s %10s %10s %10s %10s\n", "", "", "file", "reference", "file", "reference");
    for (std::size_t s = 0; s < r.surfaces.size(); ++s)
        out += format("%-14s %-7s %9.2f%% %9.2f%% %9.2f%% %9.2f%%\n", r.surfaces[s].name.c_str(),
                      r.surfaces[s].is_plane ? "plane" : "sphere", percent(r.caustic.per_surface[s], r.caustic.photons),
                      percent(r.caustic.reference_per_surface[s], r.caustic.reference_photons),
                      percent(r.global.per_surface[s], r.global.photons),
                      percent(r.global.reference_per_surface[s], r.global.reference_photons));
    out += format("%-14s %-7s %10zu %10zu %10zu %10zu\n", "photons", "", r.caustic.photons, r.caustic.reference_photons,
                  r.global.photons, r.global.reference_photons);
    out += format("%-14s %-7s %10zu %10s %10zu\n\n", "off surface", "", r.caustic.off_surface, "", r.global.off_surface);

    if (r.caustic.off_surface + r.global.off_surface > 0) {
        out += "photons off every surface (the first few of each file):\n";
        for (const auto* k : {&r.caustic, &r.global})
            for (const auto& p : k->first_off)
                out += format("  %s:%zu: (%.9g, %.9g, %.9g) is %.3g from the nearest surface '%s' (tolerance %.3g)\n",
                              (k == &r.caustic ? o.caustic_label : o.global_label).c_str(), p.line, p.position.x,
                              p.position.y, p.position.z, p.distance, p.nearest.c_str(), p.tolerance);
        out += "\n";
    }

    out += format("tests (two-sample, family level %g, Sidak: each at %.3g):\n", o.alpha, r.per_test_level);
    for (const auto& t : r.tests)
        out += format("  %-52s chi2 %10.1f  dof %3d  p %-10.3g %s\n", t.name.c_str(), t.outcome.statistic, t.outcome.dof,
                      t.outcome.p_value, t.rejected ? "REJECTED" : "ok");
    if (r.focus)
        out += format("caustic centroid on %s (within the reference's central 98%% box): file (%.4g, %.4g, %.4g), "
                      "reference (%.4g, %.4g, %.4g), %.3g apart\n",
                      r.focus->surface.c_str(), r.focus->file.x, r.focus->file.y, r.focus->file.z, r.focus->reference.x,
                      r.focus->reference.y, r.focus->reference.z, glm::length(r.focus->file - r.focus->reference));
    out += "\n";

    const auto table = [&](const diagnostic_features& features) {
        for (const proportion* f : features.all())
            out += format("  %-80s %8.4f%% %8.4f%%  z %7.1f\n", f->name.c_str(), 100.0 * f->file_share(),
                          100.0 * f->reference_share(), f->z);
        out += "\n";
    };
    out += "diagnostics (file vs reference):\n";
    table(r.features);
    if (r.features_given_simulated) {
        std::string made;
        for (mistake m : r.simulated) made += (made.empty() ? "" : "; ") + std::string(describe(m));
        out += "diagnostics against a spec run that makes the named mistakes photon-check can simulate (" + made + "):\n";
        table(*r.features_given_simulated);
    }
    return out + verdict(r);
}

namespace {

std::string quoted(const std::string& s) {
    std::string out = "\"";
    for (const char c : s) {
        const auto u = static_cast<unsigned char>(c);
        if (c == '"') out += "\\\"";
        else if (c == '\\') out += "\\\\";
        else if (c == '\n') out += "\\n";
        else if (c == '\t') out += "\\t";
        else if (u < 0x20) out += format("\\u%04x", unsigned(u));
        else out += c;
    }
    return out + "\"";
}

std::string number(double x) { return std::isfinite(x) ? format("%.17g", x) : "null"; }
std::string number(std::size_t x) { return std::to_string(x); }
std::string boolean(bool b) { return b ? "true" : "false"; }
std::string point(const dvec3& x) {
    // Appended one by one: GCC 12 warns (-Wrestrict, a false positive) on "[" + std::string.
    std::string out = "[";
    out += number(x.x);
    out += ", ";
    out += number(x.y);
    out += ", ";
    out += number(x.z);
    return out += "]";
}

/// Items joined into a JSON array.
template <class Range, class Item>
std::string array(const Range& range, Item item) {
    std::string out = "[";
    for (const auto& x : range) {
        if (out.size() > 1) out += ", ";
        out += item(x);
    }
    return out += "]";
}

std::string kind(const check_result& r, const kind_counts& k, const std::string& label) {
    std::string per_surface = "{";
    for (std::size_t s = 0; s < r.surfaces.size(); ++s)
        per_surface += (s ? ", " : "") + quoted(r.surfaces[s].name) + ": {\"file\": " + number(k.per_surface[s]) +
                       ", \"reference\": " + number(k.reference_per_surface[s]) + "}";
    per_surface += "}";
    return "{\"file\": " + quoted(label) + ", \"photons\": " + number(k.photons) + ", \"reference_photons\": " +
           number(k.reference_photons) + ", \"off_surface\": " + number(k.off_surface) +
           ", \"per_surface\": " + per_surface + ", \"first_off_surface\": " +
           array(k.first_off, [](const off_surface_photon& p) {
               return "{\"line\": " + number(p.line) + ", \"position\": " + point(p.position) + ", \"distance\": " +
                      number(p.distance) + ", \"nearest\": " + quoted(p.nearest) + ", \"tolerance\": " +
                      number(p.tolerance) + "}";
           }) +
           "}";
}

} // namespace

std::string json_report(const check_result& r) {
    const auto& o = r.options;
    std::string out = "{";
    out += "\"scene\": " + quoted(r.scene_file);
    out += ", \"pass\": " + boolean(r.pass);
    out += ", \"seed\": " + std::to_string(o.seed);
    out += ", \"alpha\": " + number(o.alpha);
    out += ", \"per_test_level\": " + number(r.per_test_level);
    out += ", \"caustic\": " + kind(r, r.caustic, o.caustic_label);
    out += ", \"global\": " + kind(r, r.global, o.global_label);
    out += ", \"tests\": " + array(r.tests, [](const test_line& t) {
        return "{\"name\": " + quoted(t.name) + ", \"statistic\": " + number(t.outcome.statistic) +
               ", \"dof\": " + std::to_string(t.outcome.dof) + ", \"p\": " + number(t.outcome.p_value) +
               ", \"rejected\": " + boolean(t.rejected) + "}";
    });
    if (r.focus)
        out += ", \"caustic_centroid\": {\"surface\": " + quoted(r.focus->surface) + ", \"file\": " + point(r.focus->file) +
               ", \"reference\": " + point(r.focus->reference) + "}";
    const auto features = [](const diagnostic_features& all) {
        return array(all.all(), [](const proportion* f) {
            return "{\"name\": " + quoted(f->name) + ", \"file_count\": " + number(f->file_count) +
                   ", \"file_total\": " + number(f->file_total) + ", \"reference_count\": " +
                   number(f->reference_count) + ", \"reference_total\": " + number(f->reference_total) +
                   ", \"z\": " + number(f->z) + "}";
        });
    };
    out += ", \"features\": " + features(r.features);
    out += ", \"simulated\": " + array(r.simulated, [](mistake m) { return quoted(identifier(m)); });
    if (r.features_given_simulated) out += ", \"features_given_simulated\": " + features(*r.features_given_simulated);
    out += ", \"reasons\": " + array(r.reasons, [](const std::string& s) { return quoted(s); });
    out += ", \"causes\": " + array(r.causes, [](const likely_cause& c) {
        return "{\"mistake\": " + quoted(identifier(c.what)) + ", \"description\": " + quoted(describe(c.what)) +
               ", \"evidence\": " + quoted(c.evidence) + "}";
    });
    return out + "}\n";
}

} // namespace photon::check
