#pragma once
/// \file
/// The umbrella header: everything a program needs to read a scene of spheres and planes, shoot
/// photons with either policy bundle, and write photon files and pictures. GLM and the standard
/// library only; meshes are in `photon/mesh/`.
#include <photon/io/output_files.hpp>
#include <photon/io/photon_file.hpp>
#include <photon/io/picture.hpp>
#include <photon/math/optics.hpp>
#include <photon/math/ray.hpp>
#include <photon/math/vec.hpp>
#include <photon/random/concepts.hpp>
#include <photon/random/directions.hpp>
#include <photon/random/glibc_rand.hpp>
#include <photon/random/pcg32.hpp>
#include <photon/scene/build.hpp>
#include <photon/scene/camera.hpp>
#include <photon/scene/description.hpp>
#include <photon/scene/material.hpp>
#include <photon/scene/parse_error.hpp>
#include <photon/scene/parser.hpp>
#include <photon/scene/plane.hpp>
#include <photon/scene/scene.hpp>
#include <photon/scene/sphere.hpp>
#include <photon/stats/distributions.hpp>
#include <photon/store/storage.hpp>
#include <photon/trace/bundles.hpp>
#include <photon/trace/flux.hpp>
#include <photon/trace/photon.hpp>
#include <photon/trace/refraction.hpp>
#include <photon/trace/tracer.hpp>
