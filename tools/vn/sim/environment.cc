#include "vn/sim/environment.h"

#include <memory>

#include "vn/nav/geoid.h"
#include "vn/nav/wmm.h"

namespace vn::sim {

Result<Environment> loadEnvironment(const std::string& data_dir, double decimal_year) {
  auto wmm = vn::nav::MagneticModel::load(data_dir + "/wmm/WMM2025.COF");
  if (!wmm) return wmm.status();
  if (Status s = wmm->checkDate(decimal_year); !s.ok()) {
    return Status::Error("scenario decimal_year: " + s.message());
  }
  auto geoid = vn::nav::Geoid::load(data_dir + "/egm96/WW15MGH_721x1440_int16be_cm.bin");
  if (!geoid) return geoid.status();
  auto magnetic = std::make_shared<const vn::nav::MagneticModel>(std::move(*wmm));
  auto egm96 = std::make_shared<const vn::nav::Geoid>(std::move(*geoid));
  Environment e;
  e.magnetic_field_ned = [magnetic](double lat, double lon, double h, double year) {
    return Eigen::Vector3d(magnetic->field(lat, lon, h, year).ned_nT * 1e-5);  // nT -> Gauss
  };
  e.geoid_undulation = [egm96](double lat, double lon) { return egm96->undulation(lat, lon); };
  return e;
}

}  // namespace vn::sim
