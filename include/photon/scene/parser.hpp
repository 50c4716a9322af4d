#pragma once
/// \file
/// The scene-file reader (interface; the implementation is being written).
#include <photon/scene/description.hpp>
#include <photon/scene/parse_error.hpp>

#include <filesystem>
#include <string>
#include <string_view>

namespace photon {

/// How strict the reader is.
struct parse_options {
    /// Skip unknown words (and the values after them) with a warning instead of failing.
    bool lenient = false;
};

/// Reads a scene from text; `file` labels positions in errors. Relative mesh paths are resolved
/// against `base_dir`.
scene_description parse_scene(std::string_view text, std::string file = "<string>",
                              parse_options options = {},
                              const std::filesystem::path& base_dir = {});

/// Reads a scene file; mesh paths resolve against its folder.
scene_description read_scene_file(const std::filesystem::path& path, parse_options options = {});

} // namespace photon
