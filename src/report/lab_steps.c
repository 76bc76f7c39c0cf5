/* The names and titles of the lab's steps and states (swingopt/report.h):
 * used by the lab (src/lab) to name its files and by the report to find
 * them. */
#include "swingopt/report.h"

static const struct {
    const char *name, *title;
} step_info[SO_LAB_NSTEPS] = {
    {"data", "data: the swing"},
    {"model", "model file leg_model.sd"},
    {"inverse", "inverse dynamics"},
    {"forward_sampled", "forward dynamics, sampled torques"},
    {"forward_consistent", "forward dynamics, consistent torques"},
    {"forward_prescribed", "pelvis and ankle prescribed, hip and knee torques"},
    {"passive", "passive swing (hip and knee free)"},
    {"passive_free_ankle", "passive swing, free ankle"},
    {"passive_ligament", "passive swing, knee ligament"},
    {"track", "feedback tracking"},
    {"collocate", "minimal torques by collocation"},
};

const char *so_lab_step_name(so_lab_step_id id)
{
    return id >= 0 && id < SO_LAB_NSTEPS ? step_info[id].name : "?";
}

const char *so_lab_step_title(so_lab_step_id id)
{
    return id >= 0 && id < SO_LAB_NSTEPS ? step_info[id].title : "?";
}

const char *so_lab_state_name(so_lab_state s)
{
    switch (s) {
    case SO_LAB_OK: return "ok";
    case SO_LAB_NOT_CONVERGED: return "not_converged";
    case SO_LAB_FAILED: return "failed";
    case SO_LAB_SKIPPED: return "skipped";
    }
    return "?";
}
