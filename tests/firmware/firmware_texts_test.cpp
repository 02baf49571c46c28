// The texts the firmware keeps in program memory (parameter names and units, status names, the
// protocol's messages), as the Mega sends them: every `params` line is the line the host's build
// of the same table formats, and the error lines that name a parameter, its unit or a code read
// as on the host.
#include <gtest/gtest.h>

#include <string>

#include "hil_board.hpp"
#include "tendril/arms/worm3dof_model.hpp"
#include "tendril/controller/params.hpp"
#include "tendril/protocol/format.hpp"

namespace tendril {
namespace {

using test::HilBoard;
using test::seconds;

TEST(FirmwareTexts, ParamsListsEveryNameAndUnitAsTheHostFormatsThem) {
  HilBoard b;
  b.boot();
  const link::Response r = b.client.request_ok("params", seconds(2));
  ASSERT_EQ(r.data.size(), controller::k_param_count);
  const auto m = worm3dof::default_model<float>();
  const controller::Params<float> defaults = controller::default_params(m);
  for (usize i = 0; i < controller::k_param_count; ++i) {
    const auto id = static_cast<controller::ParamId>(i);
    const controller::ParamDesc d = controller::param_desc(id);
    const controller::ParamBounds<float> bounds = controller::param_bounds(id, m);
    protocol::LineBuffer<> line;
    protocol::format_param(
        line, protocol::ParamInfo<float>{d.name, d.unit, defaults[id], bounds.min, bounds.max});
    EXPECT_EQ(r.data[i], std::string(line.data(), line.size()));
  }
}

TEST(FirmwareTexts, ErrorLinesNameTheCodeTheParameterAndItsUnit) {
  HilBoard b;
  b.boot();
  EXPECT_EQ(b.client.request("get no_such_name", seconds(1)).line,
            "error 406 unknown_parameter: 'no_such_name' is not a parameter (params lists them)");
  EXPECT_EQ(b.client.request("set pid1_kd 11", seconds(1)).line,
            "error 100 invalid_argument: pid1_kd 11 outside [0, 10] V*s/deg");
  EXPECT_EQ(b.client.request("set loop_hz 10", seconds(1)).line,
            "error 100 invalid_argument: loop_hz 10 outside [50, 2000] Hz");
  EXPECT_EQ(b.client.request("jump", seconds(1)).line,
            "error 400 unknown_command: 'jump' is not a command (help lists them)");
  EXPECT_EQ(b.client.request("move 1 2 3", seconds(1)).line.rfind("error 405 not_calibrated: ", 0),
            0u);
  const link::Response get = b.client.request_ok("get stall_duty_pct", seconds(1));
  ASSERT_EQ(get.data.size(), 1u);
  EXPECT_EQ(get.data[0], "param stall_duty_pct 50 % [5, 100]");
  const link::Response none = b.client.request_ok("get controller", seconds(1));
  ASSERT_EQ(none.data.size(), 1u);
  EXPECT_EQ(none.data[0], "param controller 0 - [0, 1]");
}

}  // namespace
}  // namespace tendril
