#include "signals.hpp"

#include <pthread.h>

#include <atomic>
#include <csignal>
#include <cstdlib>
#include <string>
#include <thread>

namespace canopy::cli {

namespace {
std::atomic<int> g_signal{0};
}

void handle_stop_signals(detail::StopControl& stop) {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  std::thread([set, &stop] {
    for (;;) {
      int signal = 0;
      if (sigwait(&set, &signal) != 0) continue;
      if (g_signal.exchange(signal) != 0) std::_Exit(128 + signal);
      stop.request(std::string("received ") + (signal == SIGINT ? "SIGINT" : "SIGTERM"),
                   detail::Ending::signalled);
    }
  }).detach();
}

int received_signal() { return g_signal.load(); }

}  // namespace canopy::cli
