#pragma once
// A number written with a fixed count of decimals ("0.6480"), and "" for NaN: the form of the
// training log, the losses CSV and train's stdout.
#include <string>

namespace zsm {

std::string fixed_decimals(double value, int digits = 4);

}  // namespace zsm
