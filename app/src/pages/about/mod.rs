//! The About page: the paper's full reference, the method in short with its equations typeset in
//! MathML (which browsers render natively, no fonts or scripts to load; the equations are those of
//! docs/model.md), the data sources with links and their licences (from NOTICE and
//! core/assets/README.md), and the way back to the guided start ([`crate::widgets::guide`]).

use leptos::prelude::*;

pub mod state;

use psc_core::paper;

use crate::pages::about::state::default_capacity_text;
use crate::widgets::guide::Guide;

/// Static text; nothing runs here but the button that shows the guided start again.
#[component]
pub fn AboutPage() -> impl IntoView {
    view! {
        <h2 id="page-title" tabindex="-1">"About"</h2>
        <article class="about">
            <PaperReference/>
            <ShowGuide/>
            <BuildingModel/>
            <h3>"The methods"</h3>
            <dl>
                <OptimalControl/>
                <HeuristicMethods/>
            </dl>
            <p>"Every equation, its parameters and where this reproduction departs from the paper: docs/model.md in the source."</p>
            <DataSources/>
        </article>
    }
}

/// The paper's full reference and what the lab does with it.
#[component]
fn PaperReference() -> impl IntoView {
    view! {
        <p id="paper-reference">
            "PSC-ML Lab reproduces " {paper::AUTHORS} ", "
            <cite>"“" {paper::TITLE} "”"</cite>", "
            <i>{paper::JOURNAL}</i>", "
            <a href=paper::doi_url() id="paper-doi">"doi:" {paper::DOI}</a>
            " (preprint "
            <a href=paper::arxiv_url() id="paper-link">{paper::ARXIV}</a>
            "). A heat pump heats a multi-family house (12 flats, 900 m²); the screed of the "
            "underfloor heating is the storage. Every method controls the same week in 30-min slots "
            "(336 per week); everything runs in your browser."
        </p>
    }
}

/// The button that shows the guided start again (when the app has a guide).
#[component]
fn ShowGuide() -> impl IntoView {
    let guide = use_context::<Guide>();
    view! {
        {guide.map(|g| view! {
            <p>
                <button class="btn secondary" id="guide-show" on:click=move |_| {
                    g.show();
                    request_animation_frame(|| crate::platform::focus::focus_by_id("guide-title"));
                }>"Show the guided start"</button>
                <span class="hint">" Three steps through the paper: a week, a model, Table 2."</span>
            </p>
        })}
    }
}

/// The building's storage equation, its parameters and the weekly cost.
#[component]
fn BuildingModel() -> impl IntoView {
    view! {
        <h3>"The building"</h3>
        <div class="eq">
            <math display="block" id="eq-temperature">
                <mrow>
                    <msub><mi>"T"</mi><mi>"t"</mi></msub>
                    <mo>"="</mo>
                    <msub><mi>"T"</mi><mrow><mi>"t"</mi><mo>"−"</mo><mn>"1"</mn></mrow></msub>
                    <mo>"+"</mo>
                    <mfrac>
                        <mrow>
                            <mo>"("</mo>
                            <msub><mi>"x"</mi><mi>"t"</mi></msub><mo>"·"</mo>
                            <msub><mi>"P"</mi><mtext>"max"</mtext></msub><mo>"·"</mo>
                            <msub><mi>"COP"</mi><mi>"t"</mi></msub>
                            <mo>"−"</mo><msub><mi>"Q"</mi><mi>"t"</mi></msub>
                            <mo>"−"</mo><mi>"L"</mi>
                            <mo>")"</mo><mo>"·"</mo><mi>"Δt"</mi>
                        </mrow>
                        <mi>"C"</mi>
                    </mfrac>
                </mrow>
            </math>
        </div>
        <p>
            "T"<sub>"t"</sub>" is the storage temperature at the end of slot t, x"<sub>"t"</sub>
            " the modulation (0, or 0.2 ≤ x"<sub>"t"</sub>" ≤ 1), P"<sub>"max"</sub>
            " the electrical power of the heat pump (9, 12 or 18 kW for the clusters 25, 50 and 80 "
            "kWh/(m²·a)), Q"<sub>"t"</sub>" the space-heating demand, L = 45 W the storage losses, "
            "Δt = 30 min, C = 0.07 m · 900 m² · 2400 kg/m³ · 1000 J/(kg·K) = 1.512·10⁸ J/K "
            <span id="about-capacity">{default_capacity_text()}</span>". "
            "Comfort band 20.5 °C ≤ T"<sub>"t"</sub>" ≤ 23.5 °C, T"<sub>"−1"</sub>
            " = 22 °C at the start of every week, at most 28 starts per week."
        </p>
        <div class="eq">
            <math display="block" id="eq-cop">
                <mrow>
                    <msub><mi>"COP"</mi><mi>"t"</mi></msub>
                    <mo>"="</mo>
                    <mi>"max"</mi>
                    <mo>"("</mo>
                    <mn>"1"</mn><mo>","</mo>
                    <mn>"4.44"</mn><mo>"+"</mo><mn>"0.18"</mn><mo>"·"</mo>
                    <msub><mi>"T"</mi><mrow><mtext>"out"</mtext><mo>","</mo><mi>"t"</mi></mrow></msub>
                    <mo>")"</mo>
                </mrow>
            </math>
        </div>
        <div class="eq">
            <math display="block" id="eq-cost">
                <mrow>
                    <mtext>"cost"</mtext>
                    <mo>"="</mo>
                    <munder><mo>"∑"</mo><mi>"t"</mi></munder>
                    <mo>"("</mo>
                    <msub><mi>"x"</mi><mi>"t"</mi></msub><mo>"·"</mo>
                    <msub><mi>"P"</mi><mtext>"max"</mtext></msub>
                    <mo>"+"</mo>
                    <msub><mi>"P"</mi><mrow><mtext>"el"</mtext><mo>","</mo><mi>"t"</mi></mrow></msub>
                    <mo>")"</mo><mo>"·"</mo><mi>"Δt"</mi><mo>"·"</mo>
                    <msub><mi>"p"</mi><mi>"t"</mi></msub>
                </mrow>
            </math>
        </div>
        <p>
            "P"<sub>"el,t"</sub>" is the household electricity, p"<sub>"t"</sub>" the price. Comfort "
            "is reported as degree-hours outside the band (K·h)."
        </p>
    }
}

/// Optimal control: the paper's mixed-integer programme with perfect foresight.
#[component]
fn OptimalControl() -> impl IntoView {
    view! {
        <dt>"Optimal control"</dt>
        <dd>
            "The paper's mixed-integer programme (its Eqs. 1–11) with perfect foresight of the "
            "week: on/off y"<sub>"t"</sub>" ∈ {0, 1} and starts s"<sub>"t"</sub>" ∈ {0, 1}, "
            "a"<sub>"t"</sub>" = P"<sub>"max"</sub>" · COP"<sub>"t"</sub>" · Δt / C and d"
            <sub>"t"</sub>" = (Q"<sub>"t"</sub>" + L) · Δt / C; the constant is the household's "
            "electricity, which no controller can shift:"
            <div class="eq">
                <math display="block" id="eq-objective">
                    <mtable>
                        <mtr>
                            <mtd>
                                <munder>
                                    <mtext>"minimise"</mtext>
                                    <mrow><mi>"x"</mi><mo>","</mo><mi>"y"</mi><mo>","</mo><mi>"s"</mi></mrow>
                                </munder>
                            </mtd>
                            <mtd>
                                <mrow>
                                    <munder><mo>"∑"</mo><mi>"t"</mi></munder>
                                    <msub><mi>"x"</mi><mi>"t"</mi></msub><mo>"·"</mo>
                                    <msub><mi>"P"</mi><mtext>"max"</mtext></msub><mo>"·"</mo>
                                    <mi>"Δt"</mi><mo>"·"</mo><msub><mi>"p"</mi><mi>"t"</mi></msub>
                                    <mo>"+"</mo><mtext>"const."</mtext>
                                </mrow>
                            </mtd>
                        </mtr>
                        <mtr>
                            <mtd><mtext>"subject to"</mtext></mtd>
                            <mtd>
                                <mrow>
                                    <msub><mi>"T"</mi><mi>"t"</mi></msub><mo>"="</mo>
                                    <msub><mi>"T"</mi><mrow><mi>"t"</mi><mo>"−"</mo><mn>"1"</mn></mrow></msub>
                                    <mo>"+"</mo><msub><mi>"a"</mi><mi>"t"</mi></msub>
                                    <msub><mi>"x"</mi><mi>"t"</mi></msub>
                                    <mo>"−"</mo><msub><mi>"d"</mi><mi>"t"</mi></msub>
                                </mrow>
                            </mtd>
                        </mtr>
                        <mtr>
                            <mtd></mtd>
                            <mtd>
                                <mrow>
                                    <msub><mi>"T"</mi><mtext>"min"</mtext></msub><mo>"≤"</mo>
                                    <msub><mi>"T"</mi><mi>"t"</mi></msub><mo>"≤"</mo>
                                    <msub><mi>"T"</mi><mtext>"max"</mtext></msub>
                                </mrow>
                            </mtd>
                        </mtr>
                        <mtr>
                            <mtd></mtd>
                            <mtd>
                                <mrow>
                                    <mn>"0.2"</mn><mo>"·"</mo><msub><mi>"y"</mi><mi>"t"</mi></msub>
                                    <mo>"≤"</mo><msub><mi>"x"</mi><mi>"t"</mi></msub><mo>"≤"</mo>
                                    <msub><mi>"y"</mi><mi>"t"</mi></msub>
                                </mrow>
                            </mtd>
                        </mtr>
                        <mtr>
                            <mtd></mtd>
                            <mtd>
                                <mrow>
                                    <msub><mi>"s"</mi><mi>"t"</mi></msub><mo>"≥"</mo>
                                    <msub><mi>"y"</mi><mi>"t"</mi></msub><mo>"−"</mo>
                                    <msub><mi>"y"</mi><mrow><mi>"t"</mi><mo>"−"</mo><mn>"1"</mn></mrow></msub>
                                    <mo>","</mo><mspace width="1em"/>
                                    <munder><mo>"∑"</mo><mi>"t"</mi></munder>
                                    <msub><mi>"s"</mi><mi>"t"</mi></msub><mo>"≤"</mo><mn>"28"</mn>
                                </mrow>
                            </mtd>
                        </mtr>
                    </mtable>
                </math>
            </div>
            "A bound, not a deployable controller."
        </dd>
    }
}

/// Conventional control, PSC and PSC-ML: what each decides every slot.
#[component]
fn HeuristicMethods() -> impl IntoView {
    view! {
        <dt>"Conventional control"</dt>
        <dd>
            "Holds 22 °C and ignores prices, with a hysteresis between 21.2 and 22.8 °C; the "
            "modulation that returns the storage to 22 °C, clipped to [0.2, 1]:"
            <div class="eq">
                <math display="block" id="eq-conventional">
                    <mrow>
                        <msub><mi>"x"</mi><mi>"t"</mi></msub>
                        <mo>"="</mo>
                        <mfrac>
                            <mrow>
                                <msub><mi>"Q"</mi><mi>"t"</mi></msub><mo>"+"</mo><mi>"L"</mi>
                                <mo>"+"</mo><mo>"("</mo><mn>"22"</mn><mtext>" °C"</mtext><mo>"−"</mo>
                                <msub><mi>"T"</mi><mrow><mi>"t"</mi><mo>"−"</mo><mn>"1"</mn></mrow></msub>
                                <mo>")"</mo><mo>"·"</mo><mi>"C"</mi><mo>"/"</mo><mi>"Δt"</mi>
                            </mrow>
                            <mrow>
                                <msub><mi>"P"</mi><mtext>"max"</mtext></msub><mo>"·"</mo>
                                <msub><mi>"COP"</mi><mi>"t"</mi></msub>
                            </mrow>
                        </mfrac>
                    </mrow>
                </math>
            </div>
        </dd>
        <dt>"PSC, Price-Storage-Control"</dt>
        <dd>
            "The share of the coming 24 h (48 slots) whose prices are at least the current one, "
            "and how empty the storage is:"
            <div class="eq">
                <math display="block" id="eq-pf">
                    <mrow>
                        <msub><mi>"PF"</mi><mi>"t"</mi></msub>
                        <mo>"="</mo>
                        <mfrac>
                            <mrow>
                                <mo>"|"</mo><mo>"{"</mo>
                                <mi>"k"</mi><mo>"∈"</mo>
                                <mo>"{"</mo><mi>"t"</mi><mo>","</mo><mo>"…"</mo><mo>","</mo>
                                <mi>"t"</mi><mo>"+"</mo><mn>"47"</mn><mo>"}"</mo>
                                <mo>":"</mo>
                                <msub><mi>"p"</mi><mi>"k"</mi></msub><mo>"≥"</mo>
                                <msub><mi>"p"</mi><mi>"t"</mi></msub>
                                <mo>"}"</mo><mo>"|"</mo>
                            </mrow>
                            <mn>"48"</mn>
                        </mfrac>
                    </mrow>
                </math>
            </div>
            <div class="eq">
                <math display="block" id="eq-sf">
                    <mrow>
                        <msub><mi>"SF"</mi><mi>"t"</mi></msub>
                        <mo>"="</mo>
                        <mn>"1"</mn><mo>"−"</mo>
                        <mfrac>
                            <mrow>
                                <msub><mi>"T"</mi><mrow><mi>"t"</mi><mo>"−"</mo><mn>"1"</mn></mrow></msub>
                                <mo>"−"</mo><msub><mi>"T"</mi><mtext>"min"</mtext></msub>
                            </mrow>
                            <mrow>
                                <msub><mi>"T"</mi><mtext>"max"</mtext></msub>
                                <mo>"−"</mo><msub><mi>"T"</mi><mtext>"min"</mtext></msub>
                            </mrow>
                        </mfrac>
                    </mrow>
                </math>
            </div>
            <div class="eq">
                <math display="block" id="eq-psc">
                    <mrow>
                        <msub><mi>"m"</mi><mi>"t"</mi></msub>
                        <mo>"="</mo>
                        <mi>"clip"</mi><mo>"("</mo>
                        <msub><mi>"SF"</mi><mi>"t"</mi></msub><mo>"·"</mo>
                        <msub><mi>"PF"</mi><mi>"t"</mi></msub>
                        <mo>","</mo><mn>"0"</mn><mo>","</mo><mn>"1"</mn><mo>")"</mo>
                    </mrow>
                </math>
            </div>
            "Below 10 % off, 10–20 % run at 20 %; guards: SF ≥ 0.96 → at least 20 %, SF ≥ 0.98 → at "
            "least 40 %, SF ≥ 1 → 100 %, SF < 0.04 → off. Only the day-ahead prices are needed."
        </dd>
        <dt>"PSC-ML (PSC-ANN)"</dt>
        <dd>
            "A regression model (neural network, random forest or gradient boosting) learns the "
            "optimal modulation from five features: outside temperature, starts so far this week, "
            "running in the previous slot, PF"<sub>"t"</sub>" and SF"<sub>"t"</sub>". Super-ordinate "
            "rules keep the comfort band and the start budget. The paper's best network: 5 hidden "
            "layers × 50 neurons, ReLU, Adam, batch 30, learning rate 0.0018, 20 epochs."
        </dd>
    }
}

/// Where the data come from, with their licences.
#[component]
fn DataSources() -> impl IntoView {
    view! {
        <h3 id="sources">"Data sources and licences"</h3>
        <ul class="sources">
            <li>
                <strong>"Electricity prices"</strong>" 2015, 2018 and 2021–2024 (2021, the paper's year, by default), German day-ahead: "
                "Bundesnetzagentur | "<a href="https://www.smard.de/" id="link-smard">"SMARD.de"</a>
                ", licence CC BY 4.0 (German column selected, re-encoded)."
            </li>
            <li>
                <strong>"Weather"</strong>": test reference years TRY 2015, region 3 (Hamburg), average "
                "and extreme-winter year. Quelle: "
                <a href="https://www.dwd.de/" id="link-dwd">"Deutscher Wetterdienst (DWD)"</a>"."
            </li>
            <li>
                <strong>"Building typology"</strong>": "
                <a href="https://episcope.eu/" id="link-tabula">"TABULA / EPISCOPE"</a>
                " German multi-family variants, © Institut Wohnen und Umwelt (IWU), Darmstadt, and the "
                "TABULA/EPISCOPE partners; “IWU, TABULA WebTool, www.episcope.eu”."
            </li>
            <li>
                <strong>"Household electricity"</strong>": BDEW standard load profile H25 (household), "
                "published by BDEW Bundesverband der Energie- und Wasserwirtschaft e.V."
            </li>
            <li>
                "The demand of each building is computed from these with a 5R1C model calibrated to the "
                "cluster's annual demand. The program itself: MIT OR Apache-2.0."
            </li>
        </ul>
    }
}
