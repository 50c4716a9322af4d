#pragma once
#include <photon/trace/walk.hpp>
