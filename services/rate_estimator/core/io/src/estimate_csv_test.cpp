#include "flydar/rate_estimator/io/estimate_csv.hpp"

#include <gtest/gtest.h>

#include <sstream>

using namespace flydar::rate;

TEST(EstimateCsv, RoundTripsEveryField) {
  std::stringstream s;
  io::write_estimate_header(s);
  RateOutput o;
  o.t_ns = 1'704'067'200'005'000'123LL;
  o.method = Method::Paper;
  o.state = State::Tracking;
  o.rate_rad_s = 36.4;
  o.heading_rad = 4.5;
  o.heading_valid = true;
  o.gyro_bias_rad_s = 1.5;
  o.rate_variance = 2e-5;
  o.heading_variance = 3e-4;
  o.gyro_saturated = true;
  o.revolution = 12;
  io::write_estimate_row(s, o);
  o.state = State::Lost;
  io::write_estimate_row(s, o);
  const std::string text = s.str();
  EXPECT_EQ(text.rfind("t_s,rate_hz,heading_rad,", 0), 0u);
  EXPECT_NE(text.find("\n1704067200.005000123,5.79324"), std::string::npos) << text;
  EXPECT_NE(text.find(",4.500000,36.400000,tracking,paper,1,"), std::string::npos) << text;
  io::EstimateCsvReader r(s);
  auto a = r.next();
  auto b = r.next();
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->t_ns, o.t_ns);
  EXPECT_NEAR(a->rate_rad_s, 36.4, 1e-5);
  EXPECT_EQ(a->state, State::Tracking);
  EXPECT_EQ(b->state, State::Lost);
  EXPECT_EQ(a->method, Method::Paper);
  EXPECT_TRUE(a->gyro_saturated);
  EXPECT_EQ(a->revolution, 12u);
  EXPECT_FALSE(r.next());
}
