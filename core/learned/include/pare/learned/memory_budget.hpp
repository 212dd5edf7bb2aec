#pragma once
/// @file memory_budget.hpp
/// @brief Refusing a PARE-Net run that would not fit in memory, before it starts (the CLI's
///        register and eval, the workbench's batch runs).

#include <pare/point_cloud.hpp>
#include <pare/registration/engine.hpp>

namespace pare {

/// @brief PARE-Net's predicted peak memory for these clouds (estimateParenetRun()) against
///        availableMemoryBytes(), for a ParenetEngine, or an AutoEngine where it would run the
///        network (not where it runs FPFH alone). Other engines pass.
/// @throws InvalidInput when the run would need more than 90 % of the memory available.
void checkParenetMemory(const Engine& engine, const PointCloud& source, const PointCloud& target);

}  // namespace pare
