# pipelines/Makefile -- the paper's figures 1-11 from scratch, with make.
#
#   make -C pipelines [PRESET=quick|paper] [PLATE_FRICTION=contact|centre] [-j N]
#                                                   every figure and the report
#   make -C pipelines runs                          the trajectories alone
#   make -C pipelines jobs                          the simulation job list, one command a line
#   make -C pipelines report                        OUT/REPORT.md from the data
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
include presets/$(PRESET).mk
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
ifeq ($(PLATE_FRICTION),contact)
OUT ?= out/$(PRESET)
else
OUT ?= out/$(PRESET)-$(PLATE_FRICTION)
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
# write_if_changed FILE,TEXT: rewrite FILE only when TEXT differs.
write_if_changed = $(shell mkdir -p $(dir $(1)); printf '%s\n' '$(2)' | cmp -s - $(1) 2>/dev/null || printf '%s\n' '$(2)' > $(1))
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
$(call write_if_changed,$(OUT)/args/$(1).args,--L $(call box_L,$(8)) --n $(4) --amplitude $(2) --freq $(FREQ) --en $(3) $(6) --plate-friction $(PLATE_FRICTION) --transient $(TRANSIENT) --time $(7) --every $(EVERY) --seed $(5))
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
$(call write_if_changed,$(OUT)/stamps/msd.opts,$(MSD_OPTS) $(shell cksum < $(BIN)/msd 2>/dev/null))
$(call write_if_changed,$(OUT)/stamps/fitdiff.opts,$(FIT_OPTS) $(shell cksum < $(BIN)/fitdiff 2>/dev/null))
$(call write_if_changed,$(OUT)/stamps/vdf.opts,$(VDF_OPTS) $(shell cksum < $(BIN)/vdf 2>/dev/null))
$(call write_if_changed,$(OUT)/stamps/tails.opts,$(TAIL_OPTS) $(shell cksum < $(BIN)/vdf 2>/dev/null))
$(call write_if_changed,$(OUT)/stamps/rdf.opts,$(RDF_OPTS) $(shell cksum < $(BIN)/rdf 2>/dev/null))

POINTS :=
# point_template POINT: tables of one point (Gamma, e_n, N, ceiling) over its realisations
define point_template
POINTS += $(1)
$(1)_RUNS := $(REALISATIONS:%=$(OUT)/runs/$(1)-r%.gfr)
$(OUT)/tables/msd-$(1).txt: $$($(1)_RUNS) $(OUT)/stamps/msd.opts
	@mkdir -p $$(@D)
	$(BIN)/msd --ensemble $(MSD_OPTS) -o $$@ $$($(1)_RUNS)
# D from the realisations' MSDs fitted apart: its error is their spread
$(1)_MSDS := $(REALISATIONS:%=$(OUT)/tables/msd-$(1)-r%.txt)
$(OUT)/tables/msd-$(1)-r%.txt: $(OUT)/runs/$(1)-r%.gfr $(OUT)/stamps/msd.opts
	@mkdir -p $$(@D)
	$(BIN)/msd $(MSD_OPTS) -o $$@ $$<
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
endef
$(foreach g,$(GAMMAS),$(foreach e,$(ENS),$(foreach n,$(NS),$(eval $(call point_template,G$(g)-e$(e)-n$(n))))))
$(foreach e,$(MC0_ENS),$(eval $(call point_template,G$(word 1,$(GAMMAS))-e$(e)-n$(PHI_MID)-mc0)))
TABLES := $(foreach p,$(POINTS),$(OUT)/tables/msd-$(p).txt $(OUT)/tables/D-$(p).txt $(OUT)/tables/vdf-$(p).txt $(OUT)/tables/rdf-$(p).txt)

# ---- figures: a PNG and the data table beside it ---------------------------
GA1 := $(word 1,$(GAMMAS))
GA2 := $(word 2,$(GAMMAS))
G1 := G$(GA1)
G2 := G$(GA2)
FIG := $(OUT)/figs
GP := gnuplot -e "set terminal pngcairo size 900,640 font ',11'"
# phi of a grain number: N pi sigma^2 / (4 L^2)
phi_of = $(shell awk 'BEGIN { printf "%.2f", $(1) * 3.14159265358979 * $(SIGMA) * $(SIGMA) / (4 * $(L) * $(L)) }')

FIGURES := $(foreach k,1 2 3 4 5 6 7 8 9 10 11,$(FIG)/fig$(k).png)
all: $(FIGURES) $(REPORT)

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
	$(GP) -e "data='$<'; L=$(L)" plot/fig1.gp > $@.tmp && mv $@.tmp $@

# 2: one grain's trajectory, phi low, Gamma 3.5, e_n 1 and 0.36
$(FIG)/fig2.dat: $(OUT)/runs/$(G1)-e1.0-n$(PHI_LOW)-r1.gfr $(OUT)/runs/$(G1)-e0.36-n$(PHI_LOW)-r1.gfr
	@mkdir -p $(@D)
	{ echo "# fig 2: grain 0, x y (cm); block 0 e_n = 1, block 1 e_n = 0.36"; \
	  $(BIN)/gframe dump --particle 0 --fields pos $(word 1,$^) | awk '!/^#/ { print $$3, $$4 }'; echo; echo; \
	  $(BIN)/gframe dump --particle 0 --fields pos $(word 2,$^) | awk '!/^#/ { print $$3, $$4 }'; } > $@.tmp && mv $@.tmp $@
$(FIG)/fig2.png: $(FIG)/fig2.dat plot/fig2.gp
	$(GP) -e "data='$<'" plot/fig2.gp > $@.tmp && mv $@.tmp $@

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
	$(GP) -e "data='$<'; G1='$(GA1)'; G2='$(GA2)'" plot/fig3.gp > $@.tmp && mv $@.tmp $@
$(FIG)/fig4.png: $(FIG)/fig4.dat plot/fig4.gp
	$(GP) -e "data='$<'; G1='$(GA1)'; G2='$(GA2)'" plot/fig4.gp > $@.tmp && mv $@.tmp $@

# 5: scaled VDFs; 6: with and without ceiling friction (x and y averaged)
FIG5 := $(G2)-e0.36-n$(PHI_LOW) $(G1)-e1.0-n$(PHI_LOW) $(G1)-e1.0-n$(PHI_HIGH) $(G1)-e0.36-n$(PHI_LOW)
FIG6 := $(G1)-e1.0-n$(PHI_MID) $(G1)-e0.66-n$(PHI_MID) $(G1)-e0.66-n$(PHI_MID)-mc0 $(G1)-e1.0-n$(PHI_MID)-mc0
# blocks_of PREFIX,POINTS,COLUMNS: one gnuplot data block per point, labelled
blocks_of = for p in $(2); do echo "\"$$p\""; awk '!/^\#/ { print $(3) }' $(OUT)/tables/$(1)-$$p.txt; echo; echo; done
$(FIG)/fig5.dat: $(FIG5:%=$(OUT)/tables/vdf-%.txt)
	@mkdir -p $(@D)
	{ echo "# fig 5: c = v/v_c, P(c) (x and y averaged), its stderr, unit Gaussian; one block per point"; \
	  $(call blocks_of,vdf,$(FIG5),$$1$(comma) $$4$(comma) $$7$(comma) $$8); } > $@.tmp && mv $@.tmp $@
$(FIG)/fig6.dat: $(FIG6:%=$(OUT)/tables/vdf-%.txt)
	@mkdir -p $(@D)
	{ echo "# fig 6: c, P(c), stderr, Gaussian; blocks: e 1 mu_c 0.25, e 0.66 mu_c 0.25, e 0.66 mu_c 0, e 1 mu_c 0"; \
	  $(call blocks_of,vdf,$(FIG6),$$1$(comma) $$4$(comma) $$7$(comma) $$8); } > $@.tmp && mv $@.tmp $@
$(FIG)/fig5.png: $(FIG)/fig5.dat plot/vdfs.gp
	$(GP) -e "data='$<'; nb=$(words $(FIG5)); title='fig. 5: VDFs scaled by v_c'" plot/vdfs.gp > $@.tmp && mv $@.tmp $@
$(FIG)/fig6.png: $(FIG)/fig6.dat plot/vdfs.gp
	$(GP) -e "data='$<'; nb=$(words $(FIG6)); title='fig. 6: VDFs with and without ceiling friction, Gamma $(GA1), phi 0.20'" plot/vdfs.gp > $@.tmp && mv $@.tmp $@

# 7 and 8: tails, Gamma 3.5 e_n 0.36 and Gamma 7.2 e_n 1, every phi
FIG7 := $(NS:%=$(G1)-e0.36-n%)
FIG8 := $(NS:%=$(G2)-e1.0-n%)
tails_data = { echo "\# $(1): ln c, -ln(-ln(P/P0)), stderr, Gaussian; one block per phi; fitted slopes in the block title"; \
	for p in $(2); do f=$(OUT)/tables/tails-$$p.txt; \
	  echo "\"$$p mid $$(awk '/^\# slope-mid:/ { print $$3 }' $$f) outer $$(awk '/^\# slope-outer:/ { print $$3 }' $$f)\""; \
	  awk '!/^\#/ { print $$2, $$5, $$6, $$7 }' $$f; echo; echo; done; }
$(FIG)/fig7.dat: $(FIG7:%=$(OUT)/tables/tails-%.txt)
	@mkdir -p $(@D)
	$(call tails_data,fig 7,$(FIG7)) > $@.tmp && mv $@.tmp $@
$(FIG)/fig8.dat: $(FIG8:%=$(OUT)/tables/tails-%.txt)
	@mkdir -p $(@D)
	$(call tails_data,fig 8,$(FIG8)) > $@.tmp && mv $@.tmp $@
$(FIG)/fig7.png: $(FIG)/fig7.dat plot/tails.gp
	$(GP) -e "data='$<'; nb=$(words $(FIG7)); title='fig. 7: VDF tails, Gamma $(GA1), e_n 0.36 (shifted by 0.5 per phi)'" plot/tails.gp > $@.tmp && mv $@.tmp $@
$(FIG)/fig8.png: $(FIG)/fig8.dat plot/tails.gp
	$(GP) -e "data='$<'; nb=$(words $(FIG8)); title='fig. 8: VDF tails, Gamma $(GA2), e_n 1 (shifted by 0.5 per phi)'" plot/tails.gp > $@.tmp && mv $@.tmp $@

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
	$(GP) -e "data='$<'; nb=$(words $(FIG9)); title='fig. 9: g(r) at phi 0.35'; ymin=0; ymax=0; xmax=4" plot/rdf.gp > $@.tmp && mv $@.tmp $@
$(FIG)/fig10.png: $(FIG)/fig10.dat plot/rdf.gp
	$(GP) -e "data='$<'; nb=$(words $(FIG10)); title='fig. 10: g(r) at Gamma $(GA1), every phi and e_n'; ymin=0; ymax=0; xmax=4" plot/rdf.gp > $@.tmp && mv $@.tmp $@
$(FIG)/fig11.png: $(FIG)/fig11.dat plot/rdf.gp
	$(GP) -e "data='$<'; nb=$(words $(FIG11)); title='fig. 11: tails of g(r), Gamma $(GA1)'; ymin=0.9; ymax=1.1; xmax=0" plot/rdf.gp > $@.tmp && mv $@.tmp $@

# ---- the report --------------------------------------------------------------
report: $(REPORT)
$(REPORT): $(FIG)/fig3.dat $(FIG)/fig4.dat $(FIG)/fig5.dat $(FIG)/fig6.dat $(FIG)/fig7.dat $(FIG)/fig8.dat \
           $(FIG)/fig9.dat $(FIG)/fig10.dat $(FIG)/fig11.dat $(FIG)/fig2.dat report.sh
	sh report.sh $(PRESET) $(OUT) "$(L)" "$(REALISATIONS)" "$(TRANSIENT)" "$(TIME)" "$(NS)" > $@.tmp && mv $@.tmp $@

comma := ,
.PHONY: all runs jobs report clean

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
