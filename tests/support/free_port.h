#pragma once
// A loopback TCP port nothing listens on now (the kernel's pick), for a test's rendezvous server.
namespace zsm::testing {

int free_port();

}  // namespace zsm::testing
