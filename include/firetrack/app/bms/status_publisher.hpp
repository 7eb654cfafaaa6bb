#pragma once
// The control thread publishes the BMS status through this each cycle; the
// server thread reads the latest. publish() never blocks (snapshot_channel.hpp).

#include "firetrack/app/bms/snapshot_channel.hpp"
#include "firetrack/app/bms/status_snapshot.hpp"

namespace firetrack::app::bms {

using StatusPublisher = SnapshotChannel<StatusSnapshot>;

}  // namespace firetrack::app::bms
