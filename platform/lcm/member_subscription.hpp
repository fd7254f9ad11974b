// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>

#include <lcm/lcm.h>
#include <lcm/lcm-cpp.hpp>

namespace fidpose::platform {

/// Subscribes `handler->*Method` to `channel` through LCM's C API, for host programs that use lcm::LCM.
/// lcm-cpp's own subscribe() dispatches through a templated callback in LCM's header that UBSan's type
/// check (-fsanitize=vptr) reports on every message with Debian's lcm 1.3.1; this does the same dispatch
/// without it. `queue_capacity` > 0 sets how many messages LCM queues for the subscription. Null on failure.
///
///     subscribeMember<Receiver, &Receiver::onPose>(lcm, channels.pose, &receiver, 10000);
template <class Handler, void (Handler::*Method)(const lcm::ReceiveBuffer*, const std::string&)>
lcm_subscription_t* subscribeMember(lcm::LCM& lcm, const std::string& channel, Handler* handler,
                                    int queue_capacity = 0) {
  const lcm_msg_handler_t dispatch = [](const lcm_recv_buf_t* rbuf, const char* name, void* user) {
    const lcm::ReceiveBuffer buffer{rbuf->data, rbuf->data_size, rbuf->recv_utime};
    (static_cast<Handler*>(user)->*Method)(&buffer, std::string(name));
  };
  lcm_subscription_t* subscription =
      lcm_subscribe(lcm.getUnderlyingLCM(), channel.c_str(), dispatch, handler);
  if (subscription != nullptr && queue_capacity > 0) {
    lcm_subscription_set_queue_capacity(subscription, queue_capacity);
  }
  return subscription;
}

}  // namespace fidpose::platform
