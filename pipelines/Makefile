# pipelines/Makefile -- the paper's figures 1-11 from scratch, with make.
#
#   make -C pipelines [PRESET=quick|paper] [PLATE_FRICTION=contact|centre] [MU_ROLL=X] [-j N]
#                                                   every figure and the report
#   make -C pipelines roll-scan                     rolling resistance: a scan of mu_r at two points
#   make -C pipelines results-scan                  copy the scan into results/, for committing
#   make -C pipelines compare [COMPARE_ROLL=X]      the laws side by side (a third: contact with mu_r X)
#   make -C pipelines runs                          the trajectories alone
#   make -C pipelines jobs                          the simulation job list, one command a line
#   make -C pipelines report                        OUT/REPORT.md from the data
#   make -C pipelines help                          this summary
#
# Targets are real files under out/PRESET/ (out/PRESET-centre/ for the centre
# law of plate friction): substrates, trajectories, analysis tables, figures,
# the report.  Nothing tracked is ever written: results are committed by
# copying them (make results).  A run interrupted at any moment resumes from
# its own checkpoint when make runs again (run.sh).  A trajectory depends only on its own parameters (a
# one-line args file rewritten only when its content changes) and on the
# simulator itself (a checksum of the binary, likewise), so editing an
# analysis option reruns only the analysis.  Runs are independent targets:
# make -j N runs N at once.  Every output is written to a temporary name and
# moved into place, so an interrupted make never leaves a half-written target.

# `make` alone builds everything (the run rules below come first)
.DEFAULT_GOAL := all
PRESET ?= quick
# a preset is a file in presets/ (its name and .mk): refused before anything is made
PRESETS := $(patsubst presets/%.mk,%,$(wildcard presets/*.mk))
ifeq ($(filter $(PRESET),$(PRESETS)),)
$(error PRESET='$(PRESET)': no such preset (presets: $(PRESETS)))
endif
include presets/$(PRESET).mk
# where make results copies to (the tracked folder); the smoke preset's
# numbers mean nothing, so they go there only by name
RESULTS ?= results
ifeq ($(PRESET)|$(RESULTS),smoke|results)
ifneq ($(filter results results-law,$(MAKECMDGOALS)),)
$(error PRESET=smoke tests the pipeline and makes no results: give RESULTS=DIR to copy them elsewhere)
endif
endif
BIN ?= $(abspath ../build/bin)
# the simulator and the substrate generator apart from the analysis tools, so
# that stored trajectories can be analysed by newer tools without rerunning
# them (a trajectory depends on the checksum of GRANSIM)
GRANSIM ?= $(BIN)/gransim
MKSUBSTRATE ?= $(BIN)/mksubstrate
# simulated seconds between a run's checkpoints: what an interruption costs
CHECKPOINT_EVERY ?= 1
# which velocity the plates' friction acts on (gransim --plate-friction)
PLATE_FRICTION ?= contact
# gransim takes the American spelling too; one spelling here, so that a
# sweep has one folder (a second would rerun hours of simulation)
ifeq ($(PLATE_FRICTION),center)
override PLATE_FRICTION := centre
endif
ifeq ($(filter $(PLATE_FRICTION),contact centre),)
$(error PLATE_FRICTION='$(PLATE_FRICTION)': 'contact' or 'centre')
endif
# rolling resistance of every surface (gransim --mu-roll; doc/model.md
# "Rolling resistance"), 0: none, the paper's model.  A sweep with it is a
# law of its own, in a folder of its own: out/PRESET[-LAW]-rollX
MU_ROLL ?= 0
ifneq ($(shell awk 'BEGIN { v = "$(MU_ROLL)"; exit !(v ~ /^[0-9]*\.?[0-9]+$$/ && v + 0 <= 100) }' && echo ok),ok)
$(error MU_ROLL='$(MU_ROLL)': a rolling resistance, a number from 0 to 100 such as 0.1)
endif
ROLLING := $(shell awk 'BEGIN { exit !("$(MU_ROLL)" + 0 > 0) }' && echo yes)
ROLL_ARGS := $(if $(ROLLING), --mu-roll $(MU_ROLL))
ROLL_SUFFIX := $(if $(ROLLING),-roll$(MU_ROLL))
ifeq ($(PLATE_FRICTION),contact)
OUT ?= out/$(PRESET)$(ROLL_SUFFIX)
else
OUT ?= out/$(PRESET)-$(PLATE_FRICTION)$(ROLL_SUFFIX)
endif
# absolute, so that a checkpoint's paths hold from any directory
override OUT := $(abspath $(OUT))
# set before `all` names it as a prerequisite
REPORT ?= $(OUT)/REPORT.md
SHELL := /bin/sh

# ---- parameters in plain view -------------------------------------------

SIGMA := 0.44
FREQ := 60
# the figures' subsets (paper, section "Numerical results")
PHI_LOW := $(word 1,$(NS))
PHI_MID := $(word 2,$(NS))
PHI_HIGH := $(word 5,$(NS))
FIG6_ENS := 0.66 1.0
# runs without ceiling friction: figure 6's, and e_n 0.36, of which the paper
# says "even stronger deviations are found" (not shown in its figure)
MC0_ENS := 0.36 $(FIG6_ENS)

# ---- change detection: files whose content, not mtime, is what matters ---
# write_if_changed FILE,TEXT: rewrite FILE only when TEXT differs.  A dry
# run (make -n, make help) writes nothing: a stamp it would write is made a
# target that is always remade, so -n still lists what depends on it.
DRY_RUN := $(findstring n,$(firstword -$(MAKEFLAGS)))$(if $(filter-out help,$(MAKECMDGOALS)),,$(filter help,$(MAKECMDGOALS)))
ifeq ($(DRY_RUN),)
write_if_changed = $(shell mkdir -p $(dir $(1)); printf '%s\n' '$(2)' | cmp -s - $(1) 2>/dev/null || printf '%s\n' '$(2)' > $(1))
else
write_if_changed = $(if $(shell printf '%s\n' '$(2)' | cmp -s - $(1) 2>/dev/null || echo changed),\
  $(eval $(1): dry-run-changed ; @$$(DRY_NOTE)))
DRY_NOTE = $(if $(wildcard $@),$(info make -n: $@ would change: what depends on it is remade))
.PHONY: dry-run-changed
dry-run-changed: ;
endif
SIM_STAMP := $(OUT)/stamps/gransim.sum
SUB_STAMP := $(OUT)/stamps/mksubstrate.sum
$(call write_if_changed,$(SIM_STAMP),$(shell cksum < $(GRANSIM) 2>/dev/null))
$(call write_if_changed,$(SUB_STAMP),$(shell cksum < $(MKSUBSTRATE) 2>/dev/null))

# ---- the runs -------------------------------------------------------------
# A run is named G<Gamma>-e<e_n>-n<N>[-mc0][-t<time>][-L<side>]-r<realisation>:
# -mc0 without ceiling friction (figure 6), -t80 the long runs and -L22.63
# the larger box of the paper's checks of the Einstein law.

GAMMA_OF_A = $(word $(2),$(GAMMAS))
RUNS :=
# the box of a run: BOX empty for the study's (L, subs/), big for the larger one
box_L = $(if $(1),$(BIG_L),$(L))
sub_of = $(OUT)/subs$(if $(2),-$(2))/sub-$(1).gfr
# run_template NAME,A,EN,N,R,EXTRA,TIME,BOX
define run_template
RUNS += $(1)
$(call write_if_changed,$(OUT)/args/$(1).args,--L $(call box_L,$(8)) --n $(4) --amplitude $(2) --freq $(FREQ) --en $(3) $(6) --plate-friction $(PLATE_FRICTION)$(ROLL_ARGS) --transient $(TRANSIENT) --time $(7) --every $(EVERY) --seed $(5))
$(OUT)/runs/$(1).gfr: $(call sub_of,$(5),$(8)) $(OUT)/args/$(1).args $(SIM_STAMP)
	@mkdir -p $$(@D)
	sh run.sh $(GRANSIM) $$@ $(call sub_of,$(5),$(8)) $(OUT)/args/$(1).args $(CHECKPOINT_EVERY)
endef

$(foreach a,1 2,$(foreach e,$(ENS),$(foreach n,$(NS),$(foreach r,$(REALISATIONS),\
  $(eval $(call run_template,G$(word $(a),$(GAMMAS))-e$(e)-n$(n)-r$(r),$(word $(a),$(AMPLITUDES)),$(e),$(n),$(r),,$(TIME),))))))
# figure 6: no friction with the ceiling
$(foreach e,$(MC0_ENS),$(foreach r,$(REALISATIONS),\
  $(eval $(call run_template,G$(word 1,$(GAMMAS))-e$(e)-n$(PHI_MID)-mc0-r$(r),$(word 1,$(AMPLITUDES)),$(e),$(PHI_MID),$(r),--mu-ceiling 0,$(TIME),))))
# The paper's checks of the Einstein law (section "Diffusion"): longer runs
# of a few points (LONG_SETS: Gamma index, e_n, phi index) and one point in
# a larger box (BIG_SETS, N from BIG_NS), with realisations of their own.
set_word = $(word $(2),$(subst :, ,$(1)))
$(foreach p,$(LONG_SETS),$(foreach r,$(LONG_REALISATIONS),\
  $(eval $(call run_template,G$(word $(call set_word,$(p),1),$(GAMMAS))-e$(call set_word,$(p),2)-n$(word $(call set_word,$(p),3),$(NS))-t$(LONG_TIME)-r$(r),$(word $(call set_word,$(p),1),$(AMPLITUDES)),$(call set_word,$(p),2),$(word $(call set_word,$(p),3),$(NS)),$(r),,$(LONG_TIME),))))
$(foreach p,$(BIG_SETS),$(foreach r,$(BIG_REALISATIONS),\
  $(eval $(call run_template,G$(word $(call set_word,$(p),1),$(GAMMAS))-e$(call set_word,$(p),2)-n$(word $(call set_word,$(p),3),$(BIG_NS))-L$(BIG_L)-r$(r),$(word $(call set_word,$(p),1),$(AMPLITUDES)),$(call set_word,$(p),2),$(word $(call set_word,$(p),3),$(BIG_NS)),$(r),,$(TIME),big))))

$(OUT)/subs/sub-%.gfr: $(SUB_STAMP)
	@mkdir -p $(@D)
	$(MKSUBSTRATE) --L $(L) --n $(N_SCATTERERS) --seed $* --quiet -o $@.tmp
	@mv $@.tmp $@
$(OUT)/subs-big/sub-%.gfr: $(SUB_STAMP)
	@mkdir -p $(@D)
	$(MKSUBSTRATE) --L $(BIG_L) --n $(BIG_N_SCATTERERS) --seed $* --quiet -o $@.tmp
	@mv $@.tmp $@

RUN_FILES := $(RUNS:%=$(OUT)/runs/%.gfr)

# ---- analysis: one table per point of the sweep, over its realisations ----
# Options in plain view; each table depends on a stamp of its options, so
# changing one reruns that analysis and never the dynamics.
MSD_OPTS := --max-lag $(MSD_MAX_LAG)
FIT_OPTS := --from $(FIT_FROM) --to $(FIT_TO)
VDF_OPTS := --bin 0.1 --range 6
TAIL_OPTS := --tails --bin 0.1 --range 6 --mid-from 0.5 --mid-to 1.5 --outer-from 1.5 --outer-to 3.5
RDF_OPTS := --bin 0.02
VACF_OPTS := --vacf --max-lag $(VACF_MAX_LAG)
# The paper gives no ranges for its tail fits (figures 7 and 8): the slopes
# are also fitted over these, mid-from:mid-to:outer-from:outer-to in c.
TAIL_RANGES ?= 0.5:1.5:1.5:3.5 0.3:1.2:1.2:3 0.7:1.7:1.7:3.5 0.5:1.5:2:4 0.5:1.5:2.5:4.5
$(call write_if_changed,$(OUT)/stamps/msd.opts,$(MSD_OPTS) $(LONG_MSD_MAX_LAG) $(shell cksum < $(BIN)/msd 2>/dev/null))
$(call write_if_changed,$(OUT)/stamps/fitdiff.opts,$(FIT_OPTS) $(shell cksum < $(BIN)/fitdiff 2>/dev/null))
$(call write_if_changed,$(OUT)/stamps/vdf.opts,$(VDF_OPTS) $(shell cksum < $(BIN)/vdf 2>/dev/null))
$(call write_if_changed,$(OUT)/stamps/tails.opts,$(TAIL_OPTS) $(shell cksum < $(BIN)/vdf 2>/dev/null))
$(call write_if_changed,$(OUT)/stamps/rdf.opts,$(RDF_OPTS) $(shell cksum < $(BIN)/rdf 2>/dev/null))
$(call write_if_changed,$(OUT)/stamps/vacf.opts,$(VACF_OPTS) $(shell cksum < $(BIN)/msd 2>/dev/null))

POINTS :=
# point_template POINT,REALISATIONS,MSD_MAX_LAG: tables of one point (Gamma,
# e_n, N, ceiling, run length, box) over its realisations
define point_template
POINTS += $(1)
$(1)_RUNS := $(2:%=$(OUT)/runs/$(1)-r%.gfr)
$(OUT)/tables/msd-$(1).txt: $$($(1)_RUNS) $(OUT)/stamps/msd.opts
	@mkdir -p $$(@D)
	$(BIN)/msd --ensemble --max-lag $(3) -o $$@ $$($(1)_RUNS)
# D from the realisations' MSDs fitted apart: its error is their spread
$(1)_MSDS := $(2:%=$(OUT)/tables/msd-$(1)-r%.txt)
$(OUT)/tables/msd-$(1)-r%.txt: $(OUT)/runs/$(1)-r%.gfr $(OUT)/stamps/msd.opts
	@mkdir -p $$(@D)
	$(BIN)/msd --max-lag $(3) -o $$@ $$<
$(OUT)/tables/D-$(1).txt: $$($(1)_MSDS) $(OUT)/stamps/fitdiff.opts
	$(BIN)/fitdiff $(FIT_OPTS) -o $$@ $$($(1)_MSDS) 2> $$@.log || { cat $$@.log >&2; exit 1; }
$(OUT)/tables/vdf-$(1).txt: $$($(1)_RUNS) $(OUT)/stamps/vdf.opts
	@mkdir -p $$(@D)
	$(BIN)/vdf --ensemble $(VDF_OPTS) -o $$@ $$($(1)_RUNS)
$(OUT)/tables/tails-$(1).txt: $$($(1)_RUNS) $(OUT)/stamps/tails.opts
	@mkdir -p $$(@D)
	$(BIN)/vdf --ensemble $(TAIL_OPTS) -o $$@ $$($(1)_RUNS)
$(OUT)/tables/rdf-$(1).txt: $$($(1)_RUNS) $(OUT)/stamps/rdf.opts
	@mkdir -p $$(@D)
	$(BIN)/rdf --ensemble $(RDF_OPTS) -o $$@ $$($(1)_RUNS)
$(OUT)/tables/vacf-$(1).txt: $$($(1)_RUNS) $(OUT)/stamps/vacf.opts
	@mkdir -p $$(@D)
	$(BIN)/msd --ensemble $(VACF_OPTS) -o $$@ $$($(1)_RUNS)
endef
$(foreach g,$(GAMMAS),$(foreach e,$(ENS),$(foreach n,$(NS),$(eval $(call point_template,G$(g)-e$(e)-n$(n),$(REALISATIONS),$(MSD_MAX_LAG))))))
$(foreach e,$(MC0_ENS),$(eval $(call point_template,G$(word 1,$(GAMMAS))-e$(e)-n$(PHI_MID)-mc0,$(REALISATIONS),$(MSD_MAX_LAG))))
# the points of the paper's checks of the Einstein law, and the standard
# points they are compared with
set_point = G$(word $(call set_word,$(1),1),$(GAMMAS))-e$(call set_word,$(1),2)-n$(word $(call set_word,$(1),3),$(2))
LONG_POINTS := $(foreach p,$(LONG_SETS),$(call set_point,$(p),$(NS))-t$(LONG_TIME))
BIG_POINTS := $(foreach p,$(BIG_SETS),$(call set_point,$(p),$(BIG_NS))-L$(BIG_L))
EINSTEIN_BASE := $(foreach p,$(LONG_SETS) $(BIG_SETS),$(call set_point,$(p),$(NS)))
$(foreach p,$(LONG_POINTS),$(eval $(call point_template,$(p),$(LONG_REALISATIONS),$(LONG_MSD_MAX_LAG))))
$(foreach p,$(BIG_POINTS),$(eval $(call point_template,$(p),$(BIG_REALISATIONS),$(MSD_MAX_LAG))))
EINSTEIN_POINTS := $(sort $(EINSTEIN_BASE)) $(LONG_POINTS) $(BIG_POINTS)

# D fitted over later lag windows too (EINSTEIN_FITS, from:to in s), where
# the point's MSD reaches: a D that drifts with the window is no Einstein D
EFITS :=
# efit_template POINT,FROM,TO
define efit_template
EFITS += $(OUT)/tables/Dfit-$(2)-$(3)-$(1).txt
$(OUT)/tables/Dfit-$(2)-$(3)-$(1).txt: $$($(1)_MSDS) $(OUT)/stamps/fitdiff.opts
	$(BIN)/fitdiff --from $(2) --to $(3) -o $$@ $$($(1)_MSDS) 2> $$@.log || { cat $$@.log >&2; exit 1; }
endef
lag_of = $(if $(filter $(1),$(LONG_POINTS)),$(LONG_MSD_MAX_LAG),$(MSD_MAX_LAG))
$(foreach p,$(EINSTEIN_POINTS),$(foreach f,$(EINSTEIN_FITS),\
  $(if $(shell awk 'BEGIN { exit !($(call set_word,$(f),2) <= $(call lag_of,$(p))) }' && echo y),\
    $(eval $(call efit_template,$(p),$(call set_word,$(f),1),$(call set_word,$(f),2))))))

# tails fitted over each of TAIL_RANGES, for the points of figures 7 and 8
# trange_template POINT,RANGE
define trange_template
$(OUT)/tables/tails-$(subst :,_,$(2))-$(1).txt: $$($(1)_RUNS) $(OUT)/stamps/tails.opts
	@mkdir -p $$(@D)
	$(BIN)/vdf --ensemble --tails --bin 0.1 --range 6 --mid-from $(call set_word,$(2),1) --mid-to $(call set_word,$(2),2) \
	  --outer-from $(call set_word,$(2),3) --outer-to $(call set_word,$(2),4) -o $$@ $$($(1)_RUNS)
endef

TABLES := $(foreach p,$(POINTS),$(OUT)/tables/msd-$(p).txt $(OUT)/tables/D-$(p).txt $(OUT)/tables/vdf-$(p).txt \
  $(OUT)/tables/tails-$(p).txt $(OUT)/tables/rdf-$(p).txt)

# ---- figures: a PNG and the data table beside it ---------------------------
GA1 := $(word 1,$(GAMMAS))
GA2 := $(word 2,$(GAMMAS))
G1 := G$(GA1)
G2 := G$(GA2)
FIG := $(OUT)/figs
GP := gnuplot -e "set terminal pngcairo enhanced size 900,640 font ',11'"
# phi of a grain number: N pi sigma^2 / (4 L^2)
phi_of = $(shell awk 'BEGIN { printf "%.2f", $(1) * 3.14159265358979 * $(SIGMA) * $(SIGMA) / (4 * $(L) * $(L)) }')
# label_sh: a shell function turning a point's name into words for a legend
# (G3.5-e0.36-n252-mc0 -> "Γ 3.5, e_n 0.36, φ 0.15, μ_c 0")
label_sh = label() { echo "$$1" | awk -v L=$(L) -v BL=$(BIG_L) -v s=$(SIGMA) '{ n = split($$0, a, "-"); g = substr(a[1], 2); e = substr(a[2], 2); \
  N = substr(a[3], 2); box = L; extra = ""; for (k = 4; k <= n; k++) { if (a[k] == "mc0") extra = extra ", μ_c 0"; \
  else if (a[k] ~ /^t/) extra = extra ", " substr(a[k], 2) " s"; else if (a[k] ~ /^L/) { box = substr(a[k], 2); extra = extra ", L " box } } \
  printf "Γ %s, e_n %s, φ %.2f%s\n", g, e, N * 3.14159265358979 * s * s / (4 * box * box), extra }'; }

# each figure's plot script and its settings, for one law's figure and for
# the comparison of both
FIGGP_2 := fig2.gp
FIGARGS_2 = phi='$(call phi_of,$(PHI_LOW))'; G='$(GA1)'
FIGGP_3 := fig3.gp
FIGARGS_3 = G1='$(GA1)'; G2='$(GA2)'
FIGGP_4 := fig4.gp
FIGARGS_4 = G1='$(GA1)'; G2='$(GA2)'
FIGGP_5 := vdfs.gp
FIGARGS_5 = nb=$(words $(FIG5)); title='fig. 5: VDFs scaled by v_c'
FIGGP_6 := vdfs.gp
FIGARGS_6 = nb=$(words $(FIG6)); title='fig. 6: VDFs with and without ceiling friction, Γ $(GA1), φ $(call phi_of,$(PHI_MID))'
FIGGP_7 := tails.gp
FIGARGS_7 = nb=$(words $(FIG7)); title='fig. 7: VDF tails, Γ $(GA1), e_n 0.36 (shifted by 0.5 per φ; slopes mid, outer)'
FIGGP_8 := tails.gp
FIGARGS_8 = nb=$(words $(FIG8)); title='fig. 8: VDF tails, Γ $(GA2), e_n 1 (shifted by 0.5 per φ; slopes mid, outer)'
FIGGP_9 := rdf.gp
FIGARGS_9 = nb=$(words $(FIG9)); title='fig. 9: g(r) at φ $(call phi_of,$(PHI_HIGH))'; ymin=0; ymax=0; xmax=4
FIGGP_10 := rdf.gp
FIGARGS_10 = nb=$(words $(FIG10)); title='fig. 10: g(r) at Γ $(GA1), every φ and e_n'; ymin=0; ymax=0; xmax=4
FIGGP_11 := rdf.gp
FIGARGS_11 = nb=$(words $(FIG11)); title='fig. 11: tails of g(r), Γ $(GA1)'; ymin=0.9; ymax=1.1; xmax=0
FIGGP_E1 := einstein.gp
FIGARGS_E1 = nb=$(words $(EINSTEIN_POINTS)); fit_from=$(FIT_FROM); fit_to=$(FIT_TO)
FIGGP_E2 := vacf.gp
FIGARGS_E2 = nb=$(words $(EINSTEIN_POINTS))

FIGURES := $(foreach k,1 2 3 4 5 6 7 8 9 10 11,$(FIG)/fig$(k).png)
EFIGURES := $(if $(LONG_POINTS)$(BIG_POINTS),$(FIG)/figE1.png $(FIG)/figE2.png)
all: $(FIGURES) $(EFIGURES) $(REPORT)

# 1: a snapshot from above of phi = 0.35, Gamma 3.5, e_n 0.36 (last frame, realisation 1)
SNAP := $(OUT)/runs/$(G1)-e0.36-n$(PHI_HIGH)-r1.gfr
$(FIG)/fig1.dat: $(SNAP)
	@mkdir -p $(@D)
	{ echo "# fig 1: scatterers (kind 0) and grains (kind 1) seen from above: x y radius kind (cm)"; \
	  $(BIN)/gframe dump --substrate $< | awk '!/^#/ { print $$2, $$3, 0.1, 0 }'; \
	  t=$$($(BIN)/gframe info $< | sed -n 's/.*\.\. \([0-9.e+-]*\) s.*/\1/p'); \
	  $(BIN)/gframe dump --fields pos --from $$t $< | awk -v L=$(L) '!/^#/ { x = $$3 - L * int($$3 / L); if (x < 0) x += L; \
	    y = $$4 - L * int($$4 / L); if (y < 0) y += L; print x, y, $(SIGMA) / 2, 1 }'; } > $@.tmp && mv $@.tmp $@
$(FIG)/fig1.png: $(FIG)/fig1.dat plot/fig1.gp
	$(GP) -e "data='$<'; L=$(L); phi='$(call phi_of,$(PHI_HIGH))'" plot/fig1.gp > $@.tmp && mv $@.tmp $@

# 2: one grain's trajectory, phi low, Gamma 3.5, e_n 1 and 0.36
$(FIG)/fig2.dat: $(OUT)/runs/$(G1)-e1.0-n$(PHI_LOW)-r1.gfr $(OUT)/runs/$(G1)-e0.36-n$(PHI_LOW)-r1.gfr
	@mkdir -p $(@D)
	{ echo "# fig 2: grain 0, x y (cm); block 0 e_n = 1, block 1 e_n = 0.36"; \
	  $(BIN)/gframe dump --particle 0 --fields pos $(word 1,$^) | awk '!/^#/ { print $$3, $$4 }'; echo; echo; \
	  $(BIN)/gframe dump --particle 0 --fields pos $(word 2,$^) | awk '!/^#/ { print $$3, $$4 }'; } > $@.tmp && mv $@.tmp $@
$(FIG)/fig2.png: $(FIG)/fig2.dat plot/fig2.gp
	$(GP) -e "data='$<'; labels='$(LAW_LABEL)'; $(FIGARGS_2)" plot/$(FIGGP_2) > $@.tmp && mv $@.tmp $@

# 3 and 4: D and T_g against phi, one line per (Gamma, e_n)
SWEEP := $(foreach g,$(GAMMAS),$(foreach e,$(ENS),$(foreach n,$(NS),G$(g)-e$(e)-n$(n))))
$(FIG)/fig3.dat: $(SWEEP:%=$(OUT)/tables/D-%.txt)
	@mkdir -p $(@D)
	{ echo "# fig 3: Gamma e_n phi N D (cm^2/s) D-stderr slope"; \
	  for p in $(SWEEP); do f=$(OUT)/tables/D-$$p.txt; \
	    echo "$$p" | sed 's/G\([^-]*\)-e\([^-]*\)-n\(.*\)/\1 \2 \3/' | tr '\n' ' '; \
	    awk '/^# D:/ { d = $$3 } /^# D-stderr:/ { s = $$3 } /^# slope:/ { k = $$3 } END { print d, s, k }' $$f; \
	  done | awk '{ printf "%s %s %.4f %s %s %s %s\n", $$1, $$2, $$3 * 3.14159265358979 * $(SIGMA)^2 / (4 * $(L)^2), $$3, $$4, $$5, $$6 }'; } > $@.tmp && mv $@.tmp $@
$(FIG)/fig4.dat: $(SWEEP:%=$(OUT)/tables/vdf-%.txt)
	@mkdir -p $(@D)
	{ echo "# fig 4: Gamma e_n phi N T_g (cm^2/s^2) T_g-stderr"; \
	  for p in $(SWEEP); do f=$(OUT)/tables/vdf-$$p.txt; \
	    echo "$$p" | sed 's/G\([^-]*\)-e\([^-]*\)-n\(.*\)/\1 \2 \3/' | tr '\n' ' '; \
	    awk '/^# Tg:/ { t = $$3 } /^# Tg-stderr:/ { s = $$3 } END { print t, s }' $$f; \
	  done | awk '{ printf "%s %s %.4f %s %s %s\n", $$1, $$2, $$3 * 3.14159265358979 * $(SIGMA)^2 / (4 * $(L)^2), $$3, $$4, $$5 }'; } > $@.tmp && mv $@.tmp $@
$(FIG)/fig3.png: $(FIG)/fig3.dat plot/fig3.gp
	$(GP) -e "data='$<'; labels='$(LAW_LABEL)'; $(FIGARGS_3)" plot/$(FIGGP_3) > $@.tmp && mv $@.tmp $@
$(FIG)/fig4.png: $(FIG)/fig4.dat plot/fig4.gp
	$(GP) -e "data='$<'; labels='$(LAW_LABEL)'; $(FIGARGS_4)" plot/$(FIGGP_4) > $@.tmp && mv $@.tmp $@

# 5: scaled VDFs; 6: with and without ceiling friction (x and y averaged)
FIG5 := $(G2)-e0.36-n$(PHI_LOW) $(G1)-e1.0-n$(PHI_LOW) $(G1)-e1.0-n$(PHI_HIGH) $(G1)-e0.36-n$(PHI_LOW)
FIG6 := $(G1)-e1.0-n$(PHI_MID) $(G1)-e0.66-n$(PHI_MID) $(G1)-e0.66-n$(PHI_MID)-mc0 $(G1)-e1.0-n$(PHI_MID)-mc0
# blocks_of PREFIX,POINTS,COLUMNS: one gnuplot data block per point, titled in words
blocks_of = $(label_sh); for p in $(2); do echo "\"$$(label $$p)\""; awk '!/^\#/ { print $(3) }' $(OUT)/tables/$(1)-$$p.txt; echo; echo; done
$(FIG)/fig5.dat: $(FIG5:%=$(OUT)/tables/vdf-%.txt)
	@mkdir -p $(@D)
	{ echo "# fig 5: c = v/v_c, P(c) (x and y averaged), its stderr, unit Gaussian; one block per point"; \
	  $(call blocks_of,vdf,$(FIG5),$$1$(comma) $$4$(comma) $$7$(comma) $$8); } > $@.tmp && mv $@.tmp $@
$(FIG)/fig6.dat: $(FIG6:%=$(OUT)/tables/vdf-%.txt)
	@mkdir -p $(@D)
	{ echo "# fig 6: c, P(c), stderr, Gaussian; blocks: e 1 mu_c 0.25, e 0.66 mu_c 0.25, e 0.66 mu_c 0, e 1 mu_c 0"; \
	  $(call blocks_of,vdf,$(FIG6),$$1$(comma) $$4$(comma) $$7$(comma) $$8); } > $@.tmp && mv $@.tmp $@
$(FIG)/fig5.png: $(FIG)/fig5.dat plot/vdfs.gp
	$(GP) -e "data='$<'; labels='$(LAW_LABEL)'; $(FIGARGS_5)" plot/$(FIGGP_5) > $@.tmp && mv $@.tmp $@
$(FIG)/fig6.png: $(FIG)/fig6.dat plot/vdfs.gp
	$(GP) -e "data='$<'; labels='$(LAW_LABEL)'; $(FIGARGS_6)" plot/$(FIGGP_6) > $@.tmp && mv $@.tmp $@

# 7 and 8: tails, Gamma 3.5 e_n 0.36 and Gamma 7.2 e_n 1, every phi
FIG7 := $(NS:%=$(G1)-e0.36-n%)
FIG8 := $(NS:%=$(G2)-e1.0-n%)
tails_data = { $(label_sh); echo "\# $(1): ln c, -ln(-ln(P/P0)), stderr, Gaussian; one block per phi; fitted slopes in the block title"; \
	for p in $(2); do f=$(OUT)/tables/tails-$$p.txt; \
	  echo "\"$$(label $$p): $$(awk '/^\# slope-mid:/ { m = $$3 } /^\# slope-outer:/ { o = $$3 } END { printf "%.2f, %.2f", m, o }' $$f)\""; \
	  awk '!/^\#/ { print $$2, $$5, $$6, $$7 }' $$f; echo; echo; done; }
$(FIG)/fig7.dat: $(FIG7:%=$(OUT)/tables/tails-%.txt)
	@mkdir -p $(@D)
	$(call tails_data,fig 7,$(FIG7)) > $@.tmp && mv $@.tmp $@
$(FIG)/fig8.dat: $(FIG8:%=$(OUT)/tables/tails-%.txt)
	@mkdir -p $(@D)
	$(call tails_data,fig 8,$(FIG8)) > $@.tmp && mv $@.tmp $@
$(FIG)/fig7.png: $(FIG)/fig7.dat plot/tails.gp
	$(GP) -e "data='$<'; labels='$(LAW_LABEL)'; $(FIGARGS_7)" plot/$(FIGGP_7) > $@.tmp && mv $@.tmp $@
$(FIG)/fig8.png: $(FIG)/fig8.dat plot/tails.gp
	$(GP) -e "data='$<'; labels='$(LAW_LABEL)'; $(FIGARGS_8)" plot/$(FIGGP_8) > $@.tmp && mv $@.tmp $@
$(foreach p,$(FIG7) $(FIG8),$(foreach r,$(TAIL_RANGES),$(eval $(call trange_template,$(p),$(r)))))
TRANGE_TABLES := $(foreach p,$(FIG7) $(FIG8),$(foreach r,$(TAIL_RANGES),$(OUT)/tables/tails-$(subst :,_,$(r))-$(p).txt))

# 9: g(r) at phi high for each (Gamma, e_n); 10: Gamma 3.5, every phi and e_n;
# 11: the close-up of the tails
FIG9 := $(foreach e,$(ENS),$(foreach g,$(GAMMAS),G$(g)-e$(e)-n$(PHI_HIGH)))
FIG10 := $(foreach e,$(ENS),$(foreach n,$(NS),$(G1)-e$(e)-n$(n)))
FIG11 := $(G1)-e0.36-n$(PHI_LOW) $(G1)-e0.66-n$(PHI_LOW) $(G1)-e0.36-n$(word 3,$(NS)) $(G1)-e0.66-n$(word 3,$(NS)) \
         $(G1)-e1.0-n$(PHI_LOW) $(G1)-e1.0-n$(word 3,$(NS))
$(FIG)/fig9.dat: $(FIG9:%=$(OUT)/tables/rdf-%.txt)
	@mkdir -p $(@D)
	{ echo "# fig 9: r (sigma), g(r), stderr; one block per point"; $(call blocks_of,rdf,$(FIG9),$$1$(comma) $$2$(comma) $$3); } > $@.tmp && mv $@.tmp $@
$(FIG)/fig10.dat: $(FIG10:%=$(OUT)/tables/rdf-%.txt)
	@mkdir -p $(@D)
	{ echo "# fig 10: r (sigma), g(r), stderr; one block per point"; $(call blocks_of,rdf,$(FIG10),$$1$(comma) $$2$(comma) $$3); } > $@.tmp && mv $@.tmp $@
$(FIG)/fig11.dat: $(FIG11:%=$(OUT)/tables/rdf-%.txt)
	@mkdir -p $(@D)
	{ echo "# fig 11: r (sigma), g(r), stderr; one block per point"; $(call blocks_of,rdf,$(FIG11),$$1$(comma) $$2$(comma) $$3); } > $@.tmp && mv $@.tmp $@
$(FIG)/fig9.png: $(FIG)/fig9.dat plot/rdf.gp
	$(GP) -e "data='$<'; labels='$(LAW_LABEL)'; $(FIGARGS_9)" plot/$(FIGGP_9) > $@.tmp && mv $@.tmp $@
$(FIG)/fig10.png: $(FIG)/fig10.dat plot/rdf.gp
	$(GP) -e "data='$<'; labels='$(LAW_LABEL)'; $(FIGARGS_10)" plot/$(FIGGP_10) > $@.tmp && mv $@.tmp $@
$(FIG)/fig11.png: $(FIG)/fig11.dat plot/rdf.gp
	$(GP) -e "data='$<'; labels='$(LAW_LABEL)'; $(FIGARGS_11)" plot/$(FIGGP_11) > $@.tmp && mv $@.tmp $@

# E1, E2: the checks of the Einstein law: MSD/(4t) and the local slope of
# log MSD against log t; the VACF and the Green-Kubo D, for the long runs,
# the larger box and the standard points they are compared with
$(FIG)/figE1.dat: $(EINSTEIN_POINTS:%=$(OUT)/tables/msd-%.txt)
	@mkdir -p $(@D)
	{ $(label_sh); echo "# fig E1: t (s), MSD/(4t) (cm^2/s), its stderr, local slope d ln MSD / d ln t (over a factor 1.26 in t); one block per point"; \
	  for p in $(EINSTEIN_POINTS); do echo "\"$$(label $$p)\""; \
	    awk '!/^#/ && $$1 > 0 { n++; t[n] = $$1; m[n] = $$2; s[n] = $$3 } \
	      END { j = 1; for (i = 1; i <= n; i++) { while (j < n && t[j] < t[i] / 1.122) j++; k = i; while (k < n && t[k] < t[i] * 1.122) k++; \
	        full = t[j] <= t[i] / 1.12 && t[k] >= t[i] * 1.12; \
	        sl = (full && m[k] > 0 && m[j] > 0) ? sprintf("%.4f", log(m[k] / m[j]) / log(t[k] / t[j])) : "NaN"; \
	        if (i == 1 || t[i] >= 1.02 * last) { printf "%.6g %.6g %.3g %s\n", t[i], m[i] / (4 * t[i]), s[i] / (4 * t[i]), sl; last = t[i] } } }' \
	      $(OUT)/tables/msd-$$p.txt; echo; echo; done; } > $@.tmp && mv $@.tmp $@
$(FIG)/figE2.dat: $(EINSTEIN_POINTS:%=$(OUT)/tables/vacf-%.txt)
	@mkdir -p $(@D)
	{ $(label_sh); echo "# fig E2: t (s), VACF(t)/VACF(0), its stderr, Green-Kubo D(t) (cm^2/s); one block per point"; \
	  for p in $(EINSTEIN_POINTS); do echo "\"$$(label $$p)\""; \
	    awk '!/^#/ { if (!n++) c0 = $$2; printf "%.6g %.6g %.3g %.6g\n", $$1, $$2 / c0, $$3 / c0, $$5 }' $(OUT)/tables/vacf-$$p.txt; echo; echo; done; } > $@.tmp && mv $@.tmp $@
$(FIG)/figE1.png: $(FIG)/figE1.dat plot/einstein.gp
	$(GP) -e "data='$<'; labels='$(LAW_LABEL)'; $(FIGARGS_E1)" plot/$(FIGGP_E1) > $@.tmp && mv $@.tmp $@
$(FIG)/figE2.png: $(FIG)/figE2.dat plot/vacf.gp
	$(GP) -e "data='$<'; labels='$(LAW_LABEL)'; $(FIGARGS_E2)" plot/$(FIGGP_E2) > $@.tmp && mv $@.tmp $@

# ---- the report --------------------------------------------------------------
LAW_LABEL := \"plate friction: $(PLATE_FRICTION)$(if $(ROLLING),$(comma) rolling resistance $(MU_ROLL))\"
REPORT_DEPS := $(FIG)/fig3.dat $(FIG)/fig4.dat $(FIG)/fig5.dat $(FIG)/fig6.dat $(FIG)/fig7.dat $(FIG)/fig8.dat \
  $(FIG)/fig9.dat $(FIG)/fig10.dat $(FIG)/fig11.dat $(FIG)/fig2.dat $(TABLES) $(TRANGE_TABLES) \
  $(if $(EFIGURES),$(FIG)/figE1.dat $(FIG)/figE2.dat $(EINSTEIN_POINTS:%=$(OUT)/tables/D-%.txt) $(EFITS))
# what report.sh needs to know of the preset, one shell word each
REPORT_ENV = PRESET='$(PRESET)' L='$(L)' REALISATIONS='$(REALISATIONS)' TRANSIENT='$(TRANSIENT)' TIME='$(TIME)' \
  NS='$(NS)' GAMMAS='$(GAMMAS)' ENS='$(ENS)' SIGMA='$(SIGMA)' FIT_FROM='$(FIT_FROM)' FIT_TO='$(FIT_TO)' \
  TAIL_RANGES='$(TAIL_RANGES)' LONG_POINTS='$(LONG_POINTS)' BIG_POINTS='$(BIG_POINTS)' EINSTEIN_FITS='$(EINSTEIN_FITS)' \
  LONG_TIME='$(LONG_TIME)' BIG_L='$(BIG_L)' BIG_NS='$(BIG_NS)' PHI_MID_N='$(PHI_MID)' LONG_REALISATIONS='$(LONG_REALISATIONS)'
report: $(REPORT)
$(REPORT): $(REPORT_DEPS) report.sh
	$(REPORT_ENV) sh report.sh "$(PLATE_FRICTION)=$(OUT)" > $@.tmp && mv $@.tmp $@

# ---- both laws side by side -------------------------------------------------------
# The findings of the paper under each plate-friction law, one table, and
# the figures where the laws differ with both side by side.  Each law's
# sweep is made (or found made) by a make of its own.
OUT_CONTACT ?= $(abspath out/$(PRESET))
OUT_CENTRE ?= $(abspath out/$(PRESET)-centre)
# a third law beside them: the contact law with rolling resistance
# COMPARE_ROLL on every surface (make compare COMPARE_ROLL=X); empty, the two
COMPARE_ROLL ?=
OUT_ROLL ?= $(abspath out/$(PRESET)-roll$(COMPARE_ROLL))
COMPARE ?= $(abspath out/$(PRESET)-compare)
COMPARE_FIGS := 2 3 4 5 6 7 8 9 10 11 $(if $(EFIGURES),E1 E2)
# the laws compared: name=folder, and their figures' data and legends
COMPARE_LAWS := contact=$(OUT_CONTACT) centre=$(OUT_CENTRE) $(if $(COMPARE_ROLL),contact-roll$(COMPARE_ROLL)=$(OUT_ROLL))
COMPARE_OUTS := $(OUT_CONTACT) $(OUT_CENTRE) $(if $(COMPARE_ROLL),$(OUT_ROLL))
COMPARE_LABELS := \"plate friction: contact\" \"plate friction: centre\" $(if $(COMPARE_ROLL),\"plate friction: contact + rolling resistance $(COMPARE_ROLL)\")
NCOMPARE := $(words $(COMPARE_OUTS))
GP2 := gnuplot -e "set terminal pngcairo enhanced size $(if $(COMPARE_ROLL),2200,1500),640 font ',11'"
GP2TALL := gnuplot -e "set terminal pngcairo enhanced size 1200,$(if $(COMPARE_ROLL),1600,1100) font ',11'"
compare:
	$(MAKE) PLATE_FRICTION=contact OUT=$(OUT_CONTACT) REPORT=$(OUT_CONTACT)/REPORT.md all
	$(MAKE) PLATE_FRICTION=centre OUT=$(OUT_CENTRE) REPORT=$(OUT_CENTRE)/REPORT.md all
	$(if $(COMPARE_ROLL),$(MAKE) PLATE_FRICTION=contact MU_ROLL=$(COMPARE_ROLL) OUT=$(OUT_ROLL) REPORT=$(OUT_ROLL)/REPORT.md all)
	$(MAKE) compare-only
compare-only: $(COMPARE)/REPORT.md $(COMPARE_FIGS:%=$(COMPARE)/fig%-laws.png)
$(COMPARE)/REPORT.md: report.sh $(COMPARE_OUTS:%=%/REPORT.md)
	@mkdir -p $(@D)
	$(REPORT_ENV) sh report.sh $(foreach l,$(COMPARE_LAWS),"$(l)") > $@.tmp && mv $@.tmp $@
# compare_template K: figure K of the laws side by side
define compare_template
$(COMPARE)/fig$(1)-laws.png: $(COMPARE_OUTS:%=%/figs/fig$(1).dat) plot/$(FIGGP_$(1))
	@mkdir -p $$(@D)
	$(if $(filter 3 4,$(1)),$(GP2TALL),$(GP2)) -e "data='$(COMPARE_OUTS:%=%/figs/fig$(1).dat)'; \
	  labels='$(COMPARE_LABELS)'; $(FIGARGS_$(1))" plot/$(FIGGP_$(1)) > $$@.tmp && mv $$@.tmp $$@
endef
$(foreach k,$(COMPARE_FIGS),$(eval $(call compare_template,$(k))))

# ---- rolling resistance: a scan of mu_r at two points ------------------------------
# The points where the paper shows a strong central peak of the VDF and the
# contact law gives none (Gamma 3.5, e_n 1 and Gamma 7.2, e_n 0.36, phi low),
# each mu_r of ROLL_SCAN (the preset's) a sweep folder of its own (out/PRESET
# for 0, so the contact sweep's runs count), the point's runs and tables made
# there by a make of its own; then the table and figure in out/PRESET-rollscan.
ROLL_POINTS := $(G1)-e1.0-n$(PHI_LOW) $(G2)-e0.36-n$(PHI_LOW)
LAW_SUFFIX := $(if $(filter-out contact,$(PLATE_FRICTION)),-$(PLATE_FRICTION))
roll_out = $(abspath out/$(PRESET)$(LAW_SUFFIX)$(if $(filter-out 0,$(1)),-roll$(1)))
ROLL_SCAN_DIR := $(abspath out/$(PRESET)$(LAW_SUFFIX)-rollscan)
ROLL_TABLES = $(foreach p,$(ROLL_POINTS),$(1)/tables/vdf-$(p).txt $(1)/tables/D-$(p).txt $(1)/tables/tails-$(p).txt)
roll-scan:
	$(foreach m,$(ROLL_SCAN),$(MAKE) MU_ROLL=$(m) OUT=$(call roll_out,$(m)) REPORT=$(call roll_out,$(m))/REPORT.md roll-points &&) true
	$(MAKE) roll-scan-only
roll-points: $(call ROLL_TABLES,$(OUT))
roll-scan-only: $(ROLL_SCAN_DIR)/scan.png
$(ROLL_SCAN_DIR)/scan.dat: scan.sh $(foreach m,$(ROLL_SCAN),$(call ROLL_TABLES,$(call roll_out,$(m))))
	@mkdir -p $(@D)
	sh scan.sh "$(ROLL_POINTS)" $(foreach m,$(ROLL_SCAN),$(m)=$(call roll_out,$(m))) > $@.tmp && mv $@.tmp $@
$(ROLL_SCAN_DIR)/scan.png: $(ROLL_SCAN_DIR)/scan.dat plot/scan.gp
	$(label_sh); $(GP) -e "data='$<'; labels='$(foreach p,$(ROLL_POINTS),\"$$(label $(p))\")'; \
	  x0=$(ROLL_X0); title='rolling resistance μ_r on every surface, plate friction $(PLATE_FRICTION), $(words $(REALISATIONS)) realisations of $(TRANSIENT) + $(TIME) s'" \
	  plot/scan.gp > $@.tmp && mv $@.tmp $@
# where mu_r = 0 is drawn on the scan's log axis
ROLL_X0 ?= 0.001
# the scan's products into the tracked results (a deliberate step, as make
# results): the table, the figure and each mu_r's point tables, stamped
ROLL_RESULTS := $(RESULTS)/$(PRESET)$(LAW_SUFFIX)-rollscan
results-scan: $(ROLL_SCAN_DIR)/scan.png
	rm -rf $(ROLL_RESULTS).tmp && mkdir -p $(ROLL_RESULTS).tmp
	cp $(ROLL_SCAN_DIR)/scan.dat $(ROLL_SCAN_DIR)/scan.png $(ROLL_RESULTS).tmp/
	$(foreach m,$(ROLL_SCAN),mkdir -p $(ROLL_RESULTS).tmp/tables/mu$(m) && \
	  cp $(foreach p,$(ROLL_POINTS),$(foreach t,vdf D tails,$(call roll_out,$(m))/tables/$(t)-$(p).txt)) $(ROLL_RESULTS).tmp/tables/mu$(m)/ &&) true
	{ echo "preset: $(PRESET)"; echo "plate friction: $(PLATE_FRICTION)"; echo "mu_r scanned: $(ROLL_SCAN)"; \
	  echo "points: $(ROLL_POINTS), realisations $(REALISATIONS) each"; \
	  echo "simulator built from commit: $(SIM_COMMIT)"; \
	  echo "copied by commit: $$(git rev-parse --short HEAD 2>/dev/null), $$(date -u +%Y-%m-%dT%H:%MZ)"; \
	  echo "a run's command: $$(grep -h -m1 '^# history: gransim' $(call roll_out,$(lastword $(ROLL_SCAN)))/tables/vdf-$(firstword $(ROLL_POINTS)).txt | sed 's/^# history: //')"; \
	} > $(ROLL_RESULTS).tmp/STAMP
	rm -rf $(ROLL_RESULTS) && mv $(ROLL_RESULTS).tmp $(ROLL_RESULTS)

# ---- committing results: a deliberate step ---------------------------------------
# make results copies what compare made (tables, figures with their data,
# the reports) into the tracked folder results/, stamped with the commit and
# the options that made it.  SIM_COMMIT names the commit the simulator was
# built from, when the sweep ran from another checkout.
SIM_COMMIT ?= $(shell git rev-parse --short HEAD 2>/dev/null)
results: compare
	sh results.sh "$(RESULTS)" "$(PRESET)" "$(SIM_COMMIT)" "$(COMPARE)" $(foreach l,$(COMPARE_LAWS),"$(l)")
# one law's results alone (PLATE_FRICTION, OUT), while the other's sweep runs
results-law:
	$(MAKE) REPORT=$(abspath $(OUT))/REPORT.md all
	sh results.sh "$(RESULTS)" "$(PRESET)" "$(SIM_COMMIT)" - "$(PLATE_FRICTION)=$(abspath $(OUT))"

# the usage lines at the top of this file
help:
	@sed -n '3,/^$$/p' Makefile | sed -n '/^#   make/,/^#$$/p' | sed 's/^# \{0,1\}//'

comma := ,
.PHONY: all runs jobs report compare compare-only results results-law help clean roll-scan roll-points roll-scan-only results-scan

runs: $(RUN_FILES)

# The job list: one independent shell command per run (it makes its
# substrate if no other job has yet: same seed, same bytes, atomic rename),
# for GNU parallel over ssh hosts or a Slurm array (see README.md).  Paths are
# relative to pipelines/; jobs whose trajectory exists are left out.
jobs:
	@for run in $(RUNS); do r=$${run##*-r}; out=$(OUT)/runs/$$run.gfr; \
	  case $$run in *-L$(BIG_L)-*) subs=$(OUT)/subs-big; sl=$(BIG_L); sn=$(BIG_N_SCATTERERS);; \
	    *) subs=$(OUT)/subs; sl=$(L); sn=$(N_SCATTERERS);; esac; sub=$$subs/sub-$$r.gfr; \
	  [ -s $$out ] && continue; \
	  echo "mkdir -p $$subs $(OUT)/runs && { [ -s $$sub ] || { $(MKSUBSTRATE) --L $$sl --n $$sn --seed $$r --quiet -o $$sub.\$$\$$ && mv $$sub.\$$\$$ $$sub; }; } && sh run.sh $(GRANSIM) $$out $$sub $(OUT)/args/$$run.args $(CHECKPOINT_EVERY)"; done

clean:
	rm -rf $(OUT)
