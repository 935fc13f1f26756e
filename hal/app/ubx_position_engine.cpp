#include "hal/app/ubx_position_engine.hpp"

namespace skyray::hal {

Status parse_system_letters(const char* letters, SystemMask* mask) {
  SystemMask m = 0;
  for (const char* c = letters; c != nullptr && *c != '\0'; ++c) {
    if (*c == ',') continue;
    const GnssSystem sys = system_from_letter(*c);
    if (sys == GnssSystem::kNone) return Status::kInvalidArgument;
    m = static_cast<SystemMask>(m | system_bit(sys));
  }
  if (m == 0) return Status::kInvalidArgument;
  *mask = m;
  return Status::kOk;
}

UbxPositionEngine::SinkAdapter::SinkAdapter(UbxPositionEngine* e) : self(e) {}
void UbxPositionEngine::SinkAdapter::on_obs_epoch(const ObsEpoch& epoch) { self->process_epoch(epoch); }
void UbxPositionEngine::SinkAdapter::on_ephemeris(const KeplerEphemeris& eph) { self->add_ephemeris(eph); }
void UbxPositionEngine::SinkAdapter::on_klobuchar(const KlobucharParams& ion) {
  ++self->stats_.klobuchar;
  self->set_klobuchar(ion);
}
void UbxPositionEngine::SinkAdapter::on_klobuchar_bds(const KlobucharParams& ion) { self->set_klobuchar_bds(ion); }

UbxPositionEngine::UbxPositionEngine(const PositionEngineConfig& config, PositionOutput* output)
    : config_(config), adapter_(this), output_(output), solver_(config.spp) {}

void UbxPositionEngine::add_ephemeris(const KeplerEphemeris& eph) {
  ++stats_.ephemerides;
  table_.insert(eph);
}

NavView UbxPositionEngine::nav_view() const {
  NavView nav;
  nav.eph = table_.view();
  nav.ion_gps = ion_gps_;
  nav.ion_bds = ion_bds_;
  return nav;
}

Status UbxPositionEngine::process_epoch(const ObsEpoch& epoch) {
  ++stats_.epochs;
  selected_.time = epoch.time;
  selected_.flag = epoch.flag;
  int m = 0;
  for (int i = 0; i < epoch.n && i < kMaxObsPerEpoch; ++i)
    if (system_bit(epoch.sats[i].sat.sys) & config_.spp.systems) selected_.sats[m++] = epoch.sats[i];
  selected_.n = m;
  const Status st = solver_.solve(selected_, nav_view(), Span<const MeasurementAdjust>(), &solution_);
  if (st == Status::kOk) ++stats_.solved;
  if (output_ != nullptr) {
    PositionReport r;
    r.epoch_time = epoch.time;
    r.status = st;
    r.solution = &solution_;
    r.n_obs = m;
    output_->on_position(r);
  }
  return st;
}

}  // namespace skyray::hal
