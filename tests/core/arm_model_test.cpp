#include <gtest/gtest.h>
#include "implab/arm_model.h"
TEST(ArmModel, Placeholder) { SUCCEED(); }
