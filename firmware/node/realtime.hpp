// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <pthread.h>

#include <string>

namespace fidpose::node {

/// Gives thread `thread` the real-time priority `rt_priority` (SCHED_FIFO, 1..99; 0 leaves the normal
/// scheduler) and pins it to CPU `cpu` (-1: any). Each refused setting leaves the thread as it was and
/// appends a warning naming the setting and the errno ("pipeline.rt_priority 50 refused: Operation not
/// permitted (needs CAP_SYS_NICE or LimitRTPRIO)") to `warnings`; true when everything asked was applied.
/// Start-time use.
bool applyThreadScheduling(pthread_t thread, const char* thread_name, int rt_priority, int cpu,
                           std::string* warnings);

/// Locks the process's memory, current and future (mlockall(MCL_CURRENT | MCL_FUTURE)), so that no page
/// of the frame path is ever paged out. False with a warning naming the errno when refused.
bool lockAllMemory(std::string* warnings);

/// Resident set size of this process from /proc/self/statm, bytes; -1 when unknown. Reads into a fixed
/// buffer: no allocation.
long long residentBytes();

}  // namespace fidpose::node
