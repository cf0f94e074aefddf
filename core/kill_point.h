#pragma once
// A test hook for "a killed run is rerun to completion": with ZSM_TEST_KILL_AT=STAGE:N in its
// environment, the process sends itself SIGKILL the N-th time it reaches kill_point("STAGE"), so
// a test kills it at the same moment every run instead of racing a timer. Without the variable
// (every real run) a kill point costs one branch. Stages are named where they are placed:
//   catalog-batch-written    rows of a catalog batch written, its transaction not yet committed
//   catalog-batch-committed  a catalog batch committed
//   style-bank-speakers-committed  a transaction of whole speakers' style vectors committed
// A value that does not parse is ignored (with a warning), never a kill at a guessed moment.
namespace zsm {

void kill_point(const char* stage);

}  // namespace zsm
